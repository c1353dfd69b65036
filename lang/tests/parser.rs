//! The reader's behaviour, construct by construct and error path by error path. What CLIPS
//! prints for these inputs is checked byte for byte by the golden programs
//! (`tests/programs/clips/`); these tests check the tree, the spans and recovery.

use clipsx_lang::ast::*;
use clipsx_lang::diagnostic::{render_clips, ClipsLocation, Diagnostic};
use clipsx_lang::{check_file, parse_file, SourceFile};

fn parse(text: &str) -> (Vec<Construct>, Vec<Diagnostic>) {
    parse_file(&SourceFile::new("t.clp", text))
}

fn one(text: &str) -> ConstructKind {
    let (mut constructs, diags) = parse(text);
    assert!(
        diags.is_empty(),
        "unexpected diagnostics for {text}: {diags:#?}"
    );
    assert_eq!(constructs.len(), 1, "{text}");
    constructs.remove(0).kind
}

fn error(text: &str) -> Diagnostic {
    let (_, mut diags) = parse(text);
    assert!(!diags.is_empty(), "expected an error for {text}");
    diags.remove(0)
}

fn error_id(text: &str) -> String {
    error(text).id.map(|i| i.to_string()).unwrap_or_default()
}

#[test]
fn deftemplate_slots_and_attributes() {
    let ConstructKind::Deftemplate(t) = one(
        r#"(deftemplate p "doc" (slot a (type INTEGER) (range 0 ?VARIABLE) (default 1))
            (multislot b (cardinality 1 3) (default-dynamic (create$ x)))
            (slot c (allowed-symbols x y) (default ?NONE)) (slot d (default ?DERIVE)))"#,
    ) else {
        panic!()
    };
    assert_eq!(t.name.name, "p");
    assert_eq!(t.comment.as_deref(), Some("doc"));
    assert_eq!(t.slots.len(), 4);
    assert!(!t.slots[0].multi && t.slots[1].multi);
    assert_eq!(
        t.slots[0].attributes[1].kind,
        SlotAttributeKind::Range {
            low: Some(Literal::Integer(0)),
            high: None
        }
    );
    assert!(matches!(
        t.slots[1].attributes[0].kind,
        SlotAttributeKind::Cardinality {
            low: Some(1),
            high: Some(3)
        }
    ));
    assert!(matches!(
        t.slots[2].attributes[1].kind,
        SlotAttributeKind::Default(DefaultValue::None)
    ));
    assert!(matches!(
        t.slots[3].attributes[0].kind,
        SlotAttributeKind::Default(DefaultValue::Derive)
    ));
}

#[test]
fn defrule_conditional_elements() {
    let ConstructKind::Defrule(r) = one(
        "(defrule r (declare (salience 5) (auto-focus TRUE)) (logical (g)) ?f <- (a ?x&~b|c $?)
           (not (b ?x)) (exists (c) (d)) (forall (e ?y) (f ?y)) (or (h) (and (i) (j)))
           (test (> ?x 1)) (t (s :(> ?x 1) =(+ 1 2))) => (retract ?f))",
    ) else {
        panic!()
    };
    assert_eq!(
        r.salience,
        Some(Expr {
            kind: ExprKind::Literal(Literal::Integer(5)),
            span: r.salience.as_ref().unwrap().span
        })
    );
    assert_eq!(r.auto_focus, Some(true));
    let kinds: Vec<&str> = r
        .conditions
        .iter()
        .map(|c| match &c.kind {
            CondElemKind::Pattern(_) => "pattern",
            CondElemKind::Not(_) => "not",
            CondElemKind::Exists(_) => "exists",
            CondElemKind::Forall(_) => "forall",
            CondElemKind::Logical(_) => "logical",
            CondElemKind::Or(_) => "or",
            CondElemKind::And(_) => "and",
            CondElemKind::Test(_) => "test",
        })
        .collect();
    assert_eq!(
        kinds,
        ["logical", "pattern", "not", "exists", "forall", "or", "test", "pattern"]
    );
    let CondElemKind::Pattern(p) = &r.conditions[1].kind else {
        panic!()
    };
    assert_eq!(p.binding.as_ref().unwrap().text, "f");
    let PatternItem::Field(c) = &p.items[0] else {
        panic!()
    };
    // ?x & ~b | c: two alternatives, the first a conjunction.
    assert_eq!(c.alternatives.len(), 2);
    assert_eq!(c.alternatives[0].len(), 2);
    assert!(c.alternatives[0][1].negated);
    assert!(
        matches!(p.items[1], PatternItem::Field(Constraint { ref alternatives, .. }) if alternatives[0][0].kind == TermKind::MultiWildcard)
    );
    let CondElemKind::Pattern(t) = &r.conditions[7].kind else {
        panic!()
    };
    let PatternItem::Slot(s) = &t.items[0] else {
        panic!("a parenthesised item is a slot")
    };
    assert!(matches!(
        s.constraints[0].alternatives[0][0].kind,
        TermKind::Predicate(_)
    ));
    assert!(matches!(
        s.constraints[1].alternatives[0][0].kind,
        TermKind::ReturnValue(_)
    ));
    assert_eq!(r.actions.len(), 1);
}

#[test]
fn special_forms_are_typed_nodes() {
    let ConstructKind::Deffunction(f) = one(
        "(deffunction f (?a $?r) (if ?a then 1 else 2) (while ?a do (break)) (loop-for-count (?i 1 3) (+ ?i 1))
           (switch ?a (case 1 then x) (default y)) (foreach ?e ?r ?e) (progn$ (?e ?r) ?e-index)
           (bind ?z 1) (do-for-fact ((?p t)) TRUE ?p) (return ?z))",
    ) else {
        panic!()
    };
    assert_eq!(f.params.len(), 1);
    assert_eq!(f.rest.as_ref().unwrap().text, "r");
    let forms: Vec<&str> = f
        .body
        .iter()
        .map(|e| match &e.kind {
            ExprKind::If(_) => "if",
            ExprKind::While(_) => "while",
            ExprKind::LoopForCount(_) => "loop",
            ExprKind::Switch(_) => "switch",
            ExprKind::Foreach(fe) if fe.form == ForeachForm::Foreach => "foreach",
            ExprKind::Foreach(_) => "progn$",
            ExprKind::Bind(_) => "bind",
            ExprKind::Query(_) => "query",
            ExprKind::Call(c) => c.name.text.as_str(),
            _ => "other",
        })
        .collect();
    assert_eq!(
        forms,
        ["if", "while", "loop", "switch", "foreach", "progn$", "bind", "query", "return"]
    );
}

#[test]
fn other_constructs() {
    assert!(
        matches!(one("(deffacts d (a 1) (b (c 2)))"), ConstructKind::Deffacts(d) if d.facts.len() == 2)
    );
    let ConstructKind::Defmodule(m) =
        one("(defmodule M (import MAIN deftemplate a b) (export ?ALL))")
    else {
        panic!()
    };
    assert_eq!(m.ports.len(), 2);
    assert_eq!(m.ports[0].import_from.as_ref().unwrap().text, "MAIN");
    assert!(matches!(&m.ports[0].items, PortItems::Names(n) if n.len() == 2));
    assert!(matches!(m.ports[1].items, PortItems::All));
    assert!(matches!(
        one("(defgeneric g)"),
        ConstructKind::Defgeneric(_)
    ));
    let ConstructKind::Defmethod(m) =
        one("(defmethod g 3 ((?a INTEGER FLOAT) (?b (> ?b 1)) $?r) ?a)")
    else {
        panic!()
    };
    assert_eq!(m.index, Some(3));
    assert_eq!(m.params[0].types.len(), 2);
    assert!(m.params[1].query.is_some());
    assert!(m.rest.is_some());
    let ConstructKind::Defglobal(g) = one("(defglobal ?*x* = 1)") else {
        panic!()
    };
    assert_eq!(g.globals[0].name.text, "x");
}

#[test]
fn a_defglobal_yields_one_part_per_variable() {
    let (constructs, diags) = parse("(defglobal ?*a* = 1 ?*b* = 2)");
    assert!(diags.is_empty());
    let pretty: Vec<&str> = constructs.iter().map(|c| c.pretty.as_str()).collect();
    assert_eq!(
        pretty,
        ["(defglobal MAIN ?*a* = 1)", "(defglobal MAIN ?*b* = 2)"]
    );
}

#[test]
fn error_ids_for_common_mistakes() {
    let cases = [
        ("(defrule)", "CSTRCPSR2"),
        ("(defrule r (a) (b))", "PRNTUTIL2"),
        ("(deftemplate t (slot))", "PRNTUTIL2"),
        ("(deftemplate t (slot a (type FOO)))", "PRNTUTIL2"),
        ("(deftemplate t (slot a) (slot a))", "PRNTUTIL5"),
        ("(deftemplate t (slot a (cardinality 1 2)))", "CSTRNPSR5"),
        ("(deftemplate t (slot a (range 5 1)))", "CSTRNPSR2"),
        (
            "(deftemplate t (slot a (allowed-values 1) (allowed-integers 2)))",
            "CSTRNPSR3",
        ),
        (
            "(deftemplate t (slot a (type INTEGER) (default x)))",
            "CSTRNCHK1",
        ),
        ("(deftemplate t (slot a (default 1 2)))", "DEFAULT1"),
        ("(defrule r (declare (salience x)) =>)", "PRNTUTIL10"),
        ("(defrule r (declare (salience 20000)) =>)", "PRNTUTIL9"),
        ("(defrule r (not ?f <- (a)) =>)", "RULELHS2"),
        ("(defrule r (a) (logical (b)) =>)", "RULEPSR1"),
        ("(defrule r (a $?x&?y) =>)", "PATTERN2"),
        ("(defrule r (a) => (printout t ?y))", "PRCCODE3"),
        ("(deffunction f (?a ?a))", "PRCCODE7"),
        ("(deffunction f ($?a ?b))", "PRCCODE8"),
        ("(deffunction f () (3))", "EXPRNPSR1"),
        (
            "(deffunction f () (loop-for-count (?i 3) (bind ?i 1)))",
            "PRCDRPSR1",
        ),
        (
            "(deffunction f () (switch 1 (case 1 then) (case 1 then)))",
            "PRCDRPSR3",
        ),
        ("(deffunction f () (break))", "PRCDRPSR2"),
        ("(deffacts d (a ?x))", "PRNTUTIL6"),
        ("(defgeneric g x)", "GENRCPSR1"),
        ("(defmethod g ((?a FOO)))", "GENRCPSR14"),
        ("foo", "CSTRCPSR1"),
    ];
    for (text, id) in cases {
        assert_eq!(error_id(text), id, "{text}");
    }
}

#[test]
fn the_echo_stops_at_the_offending_token() {
    // As in CLIPS, the space written before the next field stays when that field is the end.
    let d = error("(defrule r (a ?x)\n  (b =>");
    assert_eq!(
        d.echo.as_deref(),
        Some("(defrule MAIN::r\n   (a ?x)\n   (b => ")
    );
    let file = SourceFile::new("t.clp", "(defrule r (a ?x)\n  (b =>");
    assert!(render_clips(&d, ClipsLocation::Loading(&file))
        .starts_with("\n[PRNTUTIL2] t.clp, Line 2: Syntax Error:"));
}

#[test]
fn spans_point_at_the_offending_text() {
    let text = "(deftemplate t\n  (slot a (type FOO)))";
    let d = error(text);
    assert_eq!(&text[d.span.range()], "FOO");
    assert!(d.label.is_some(), "clipsx adds a label under the underline");
}

#[test]
fn recovery_resumes_at_the_next_construct() {
    let (constructs, diags) = parse("(deftemplate bad (slot))\n(deffunction ok () 1)\n(deftemplate t (slot))\n(defglobal ?*g* = 1)");
    assert_eq!(diags.len(), 2);
    let names: Vec<&str> = constructs.iter().map(|c| c.kind.keyword()).collect();
    assert_eq!(names, ["deffunction", "defglobal"]);
}

#[test]
fn recovery_is_by_token_as_in_clips() {
    // The broken rule reads `(deffunction ok ...)` as a pattern and fails inside it, so the
    // deffunction is lost, as it is in CLIPS; the defglobal after it is found again.
    let (constructs, diags) =
        parse("(defrule bad (a) (b)\n(deffunction ok () 1)\n(defglobal ?*g* = 1)");
    assert_eq!(diags.len(), 1);
    let names: Vec<&str> = constructs.iter().map(|c| c.kind.keyword()).collect();
    assert_eq!(names, ["defglobal"]);
}

#[test]
fn garbage_between_constructs_is_reported_once() {
    let (constructs, diags) = parse("foo bar (baz) 1 2 (defrule r =>) ) )");
    assert_eq!(constructs.len(), 1);
    assert_eq!(
        diags
            .iter()
            .filter(|d| d.message.starts_with("Expected the beginning"))
            .count(),
        2
    );
}

#[test]
fn check_reads_commands_and_constructs_and_reports_every_form() {
    let file = SourceFile::new("t.clp", "(load* x.clp)\n(defrule a (b) =>)\n(printout t (foo))\n(deftemplate t (slot))\n(defrule c (d)");
    let diags = check_file(&file);
    assert_eq!(diags.len(), 2, "{diags:#?}");
    assert!(diags[1]
        .related
        .iter()
        .any(|(_, note)| note.contains("never closed")));
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    for depth in [1_500usize, 100_000] {
        let text = format!(
            "(defrule r (a) => {}{})",
            "(f ".repeat(depth),
            ")".repeat(depth)
        );
        let d = error(&text);
        assert!(d.message.contains("nested more than"), "{}", d.message);
        let lhs = format!(
            "(defrule r {} =>)",
            "(not ".repeat(depth) + "(a)" + &")".repeat(depth)
        );
        assert!(error(&lhs).message.contains("nested more than"));
        let file = SourceFile::new(
            "t.clp",
            format!("{}x{}", "(".repeat(depth), ")".repeat(depth)),
        );
        let _ = check_file(&file);
    }
}

#[test]
fn huge_lines_and_binary_input_do_not_panic() {
    let long = format!("(deffacts big (a {}))", "x ".repeat(5_000_000));
    let (constructs, diags) = parse(&long);
    assert!(diags.is_empty());
    assert_eq!(constructs.len(), 1);
    let garbage: Vec<u8> = (0..200_000u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    let file = SourceFile::from_bytes("garbage.bin", &garbage);
    let _ = check_file(&file);
    let _ = parse_file(&file);
    let unbalanced = SourceFile::new("u.clp", "(((((((((((((((((((((((((((((".repeat(1000));
    let _ = check_file(&unbalanced);
    let _ = parse_file(&unbalanced);
}

#[test]
fn every_construct_span_lies_in_the_input_and_in_order() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/programs/clips/pretty/actions.clp"
    ))
    .unwrap();
    let (constructs, _) = parse(&text);
    let mut last = 0;
    for c in &constructs {
        assert!(c.span.start >= last && c.span.end as usize <= text.len());
        assert!(text[c.span.range()].starts_with('(') && text[c.span.range()].ends_with(')'));
        last = c.span.end;
    }
}

#[test]
fn nesting_up_to_the_limit_is_fine_on_a_small_stack() {
    // 900 nested calls, read on a thread with a 1 MiB stack: the reader grows its own stack.
    let text = format!(
        "(deffunction f () {}1{})",
        "(+ 1 ".repeat(900),
        ")".repeat(900)
    );
    let handle = std::thread::Builder::new()
        .stack_size(1024 * 1024)
        .spawn(move || {
            let (constructs, diags) = parse(&text);
            (constructs.len(), diags.len())
        })
        .unwrap();
    assert_eq!(handle.join().unwrap(), (1, 0));
}
