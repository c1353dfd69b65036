//! The check CLIPS makes on a rule's left-hand side once the whole rule is read: a variable
//! used in a test, a predicate or return-value constraint, or a negated field constraint
//! must be bound by an earlier pattern, in the same scope (`[ANALYSIS4]`). Bindings inside
//! `not`, `exists` and `forall` stay inside them; after an `or`, only what every branch
//! binds is known. Conditional elements are numbered in the order they are written.

use crate::ast::*;
use crate::diagnostic::{Diagnostic, ErrorId};
use crate::source::Span;
use rustc_hash::FxHashSet as HashSet;

/// Where an unbound variable was met.
struct Found {
    variable: String,
    /// The expression holding it, as CLIPS shows it (none for a `~?x` constraint).
    expression: Option<String>,
    /// `CE #2`, `CE #1 field #3`, `CE #1 slot 'z'`.
    place: String,
}

/// Where in a rule's LHS something is, as CLIPS's messages name it (`CE #2`, `CE #1 field
/// #3`, `CE #1 slot 'z'`). The text is made only for a message: the analyses visit every
/// field of every rule.
#[derive(Clone, Copy)]
pub enum Place<'a> {
    /// A `test` CE.
    Ce(usize),
    /// A field of an ordered pattern (1-based).
    Field(usize, usize),
    Slot(usize, &'a str),
}

impl Place<'_> {
    pub fn text(self) -> String {
        match self {
            Place::Ce(ce) => format!("CE #{ce}"),
            Place::Field(ce, field) => format!("CE #{ce} field #{field}"),
            Place::Slot(ce, slot) => format!("CE #{ce} slot '{slot}'"),
        }
    }
}

/// `[ANALYSIS4]` for the first variable of `ces` used before it is bound; `at` is where the
/// rule ends (CLIPS reports once the rule is read).
pub(super) fn unbound_in_lhs(ces: &[CondElem], at: Span) -> Option<Diagnostic> {
    let mut walk = Walk { number: 0 };
    let found = walk.ces(ces, &mut HashSet::default())?;
    let message = match found.expression {
        Some(e) => format!(
            "Variable ?{} found in the expression {e}\nwas referenced in {} before being defined.",
            found.variable, found.place
        ),
        None => format!(
            "Variable ?{} was referenced in {} before being defined.",
            found.variable, found.place
        ),
    };
    Some(Diagnostic::error(
        Some(ErrorId::new("ANALYSIS", 4)),
        message,
        at,
    ))
}

struct Walk {
    /// The number of the last conditional element met.
    number: usize,
}

/// `[ANALYSIS1]` for a pattern address bound twice, `[ANALYSIS2]` for one bound before in a
/// pattern's field: the first met, in the scope rules of [`unbound_in_lhs`] (an `or`'s
/// branches and the inside of `not`, `exists` and `forall` apart). CLIPS reports it and
/// goes on with the check of unbound variables (`[ANALYSIS4]`), without the one of mixed
/// variables.
pub(super) fn misused_pattern_address(ces: &[CondElem], at: Span) -> Option<Diagnostic> {
    let mut number = 0;
    let (name, ce, twice) = first_misused(ces, &mut Addresses::default(), &mut number)?;
    let message = if twice {
        format!("Duplicate pattern-address ?{name} found in CE #{ce}.")
    } else {
        format!(
            "Pattern-address ?{name} used in CE #{ce} was previously bound within a pattern CE."
        )
    };
    let id = ErrorId::new("ANALYSIS", if twice { 1 } else { 2 });
    Some(Diagnostic::error(Some(id), message, at))
}

/// The variables bound so far as pattern addresses and in patterns' fields.
#[derive(Clone, Default)]
struct Addresses {
    addresses: HashSet<String>,
    fields: HashSet<String>,
}

/// The first misused address: its name, its CE's number, and whether it was bound twice.
fn first_misused(
    ces: &[CondElem],
    seen: &mut Addresses,
    number: &mut usize,
) -> Option<(String, usize, bool)> {
    for ce in ces {
        let found = match &ce.kind {
            CondElemKind::Pattern(p) => {
                *number += 1;
                let mut found = None;
                if let Some(b) = &p.binding {
                    if seen.addresses.contains(&b.text) {
                        found = Some((b.text.clone(), *number, true));
                    } else if seen.fields.contains(&b.text) {
                        found = Some((b.text.clone(), *number, false));
                    }
                    seen.addresses.insert(b.text.clone());
                }
                for term in p.terms() {
                    if let TermKind::Variable(v) | TermKind::MultiVariable(v) = &term.kind {
                        seen.fields.insert(v.clone());
                    }
                }
                found
            }
            CondElemKind::Test(_) => {
                *number += 1;
                None
            }
            CondElemKind::And(list) | CondElemKind::Logical(list) => {
                first_misused(list, seen, number)
            }
            CondElemKind::Not(inner) => {
                first_misused(std::slice::from_ref(inner), &mut seen.clone(), number)
            }
            CondElemKind::Exists(list) | CondElemKind::Forall(list) => {
                first_misused(list, &mut seen.clone(), number)
            }
            CondElemKind::Or(branches) => branches
                .iter()
                .find_map(|b| first_misused(std::slice::from_ref(b), &mut seen.clone(), number)),
        };
        if found.is_some() {
            return found;
        }
    }
    None
}

impl Walk {
    fn ces(&mut self, ces: &[CondElem], bound: &mut HashSet<String>) -> Option<Found> {
        ces.iter().find_map(|ce| self.ce(ce, bound))
    }

    fn ce(&mut self, ce: &CondElem, bound: &mut HashSet<String>) -> Option<Found> {
        match &ce.kind {
            CondElemKind::Pattern(p) => {
                self.number += 1;
                self.pattern(p, bound)
            }
            CondElemKind::Test(e) => {
                self.number += 1;
                in_expression(e, bound, Place::Ce(self.number))
            }
            CondElemKind::And(list) | CondElemKind::Logical(list) => self.ces(list, bound),
            CondElemKind::Not(inner) => self.ce(inner, &mut bound.clone()),
            CondElemKind::Exists(list) | CondElemKind::Forall(list) => {
                self.ces(list, &mut bound.clone())
            }
            CondElemKind::Or(branches) => {
                let mut common: Option<HashSet<String>> = None;
                for branch in branches {
                    let mut local = bound.clone();
                    if let Some(found) = self.ce(branch, &mut local) {
                        return Some(found);
                    }
                    common = Some(match common {
                        None => local,
                        Some(c) => c.intersection(&local).cloned().collect(),
                    });
                }
                if let Some(c) = common {
                    *bound = c;
                }
                None
            }
        }
    }

    fn pattern(&mut self, p: &Pattern, bound: &mut HashSet<String>) -> Option<Found> {
        for (i, item) in p.items.iter().enumerate() {
            let (constraints, place) = match item {
                PatternItem::Field(c) => {
                    (std::slice::from_ref(c), Place::Field(self.number, i + 1))
                }
                PatternItem::Slot(s) => (
                    s.constraints.as_slice(),
                    Place::Slot(self.number, &s.name.text),
                ),
            };
            for constraint in constraints {
                if let Some(found) = self.constraint(constraint, bound, place) {
                    return Some(found);
                }
            }
        }
        if let Some(b) = &p.binding {
            bound.insert(b.text.clone());
        }
        None
    }

    /// One field's constraint: its leading variable binds the field when it stands alone or
    /// is followed by `&`; every other variable in it refers to an earlier binding.
    fn constraint(
        &mut self,
        c: &Constraint,
        bound: &mut HashSet<String>,
        place: Place<'_>,
    ) -> Option<Found> {
        let binder = match c.alternatives.as_slice() {
            [only] => only.first(),
            [first, ..] if first.len() > 1 => first.first(),
            _ => None,
        };
        for term in c.alternatives.iter().flatten() {
            let binds = !term.negated && binder.is_some_and(|b| std::ptr::eq(b, term));
            match &term.kind {
                TermKind::Variable(v) | TermKind::MultiVariable(v) if binds => {
                    bound.insert(v.clone());
                }
                TermKind::Variable(v) | TermKind::MultiVariable(v) => {
                    if !bound.contains(v) {
                        return Some(Found {
                            variable: v.clone(),
                            expression: None,
                            place: place.text(),
                        });
                    }
                }
                TermKind::Predicate(e) | TermKind::ReturnValue(e) => {
                    if let Some(found) = in_expression(e, bound, place) {
                        return Some(found);
                    }
                }
                _ => {}
            }
        }
        None
    }
}

/// `[ANALYSIS3]` for the first variable the patterns of `ces` use both as `?x` and as `$?x`
/// (a fact-address variable is a single-field one).
pub(super) fn mixed_variable(ces: &[CondElem], at: Span) -> Option<Diagnostic> {
    let mut single = HashSet::default();
    let mut multi = HashSet::default();
    let name = first_mixed(ces, &mut single, &mut multi)?;
    Some(Diagnostic::error(
        Some(ErrorId::new("ANALYSIS", 3)),
        format!("Variable ?{name} is used as both a single and multifield variable in the LHS."),
        at,
    ))
}

fn first_mixed(
    ces: &[CondElem],
    single: &mut HashSet<String>,
    multi: &mut HashSet<String>,
) -> Option<String> {
    for ce in ces {
        let found = match &ce.kind {
            CondElemKind::Pattern(p) => mixed_in_pattern(p, single, multi),
            CondElemKind::Test(_) => None,
            CondElemKind::Not(inner) => first_mixed(std::slice::from_ref(inner), single, multi),
            CondElemKind::And(list)
            | CondElemKind::Or(list)
            | CondElemKind::Logical(list)
            | CondElemKind::Exists(list)
            | CondElemKind::Forall(list) => first_mixed(list, single, multi),
        };
        if found.is_some() {
            return found;
        }
    }
    None
}

fn mixed_in_pattern(
    p: &Pattern,
    single: &mut HashSet<String>,
    multi: &mut HashSet<String>,
) -> Option<String> {
    let constraints = p.items.iter().flat_map(|item| match item {
        PatternItem::Field(c) => std::slice::from_ref(c).iter(),
        PatternItem::Slot(s) => s.constraints.iter(),
    });
    for term in constraints.flat_map(|c| c.alternatives.iter().flatten()) {
        let (name, is_multi) = match &term.kind {
            TermKind::Variable(v) => (v, false),
            TermKind::MultiVariable(v) => (v, true),
            _ => continue,
        };
        let (mine, other) = match is_multi {
            true => (&mut *multi, &*single),
            false => (&mut *single, &*multi),
        };
        if other.contains(name) {
            return Some(name.clone());
        }
        mine.insert(name.clone());
    }
    let b = p.binding.as_ref()?;
    if multi.contains(&b.text) {
        return Some(b.text.clone());
    }
    single.insert(b.text.clone());
    None
}

/// The first variable of `e` (left to right, depth first) not in `bound`, with the call
/// that holds it.
fn in_expression(e: &Expr, bound: &HashSet<String>, place: Place<'_>) -> Option<Found> {
    let (variable, holder) = first_unbound(e, None, bound)?;
    Some(Found {
        variable,
        expression: Some(expression_text(holder)),
        place: place.text(),
    })
}

fn first_unbound<'a>(
    e: &'a Expr,
    holder: Option<&'a Expr>,
    bound: &HashSet<String>,
) -> Option<(String, &'a Expr)> {
    match &e.kind {
        ExprKind::Variable(v) | ExprKind::MultiVariable(v) if !bound.contains(v) => {
            Some((v.clone(), holder.unwrap_or(e)))
        }
        ExprKind::Call(call) => call
            .args
            .iter()
            .find_map(|a| first_unbound(a, Some(e), bound)),
        _ => None,
    }
}

/// An expression as CLIPS prints it in its rule analysis messages: calls with their arguments
/// separated by single spaces, multifield variables without their `$`.
pub fn expression_text(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Literal(lit) => match lit {
            Literal::Symbol(s) => s.to_string(),
            Literal::String(s) => format!("\"{s}\""),
            Literal::Integer(i) => i.to_string(),
            Literal::Float(f) => crate::number::format_float(*f),
            Literal::InstanceName(s) => format!("[{s}]"),
        },
        ExprKind::Variable(v) | ExprKind::MultiVariable(v) => format!("?{v}"),
        ExprKind::Global(g) | ExprKind::MultiGlobal(g) => format!("?*{g}*"),
        ExprKind::Call(call) => {
            let mut text = format!("({}", call.name.text);
            for arg in &call.args {
                text.push(' ');
                text.push_str(&expression_text(arg));
            }
            text.push(')');
            text
        }
        _ => String::from("(...)"),
    }
}

/// Whether `value`, an expression given a single-field slot, can never be a single field:
/// a call of a builtin that returns a multifield or nothing, a `find-all-facts` (CLIPS's
/// `[TMPLTDEF2]` when the fact form is read; `expand$` and deffunctions are left to the
/// run). [`Parser::template_fact`](super::Parser) also refuses a `$?x` variable, which a
/// rule's `modify` and `duplicate` take (CLIPS checks those after binding the rule's
/// variables).
pub(super) fn never_single_field(value: &Expr, env: &dyn super::ParseEnv) -> bool {
    match &value.kind {
        ExprKind::Call(c) => env.returns_no_single_field(&c.name.text),
        ExprKind::Query(q) => matches!(q.kind, QueryKind::FindAllFacts),
        _ => false,
    }
}

/// CLIPS's `[TMPLTDEF2]` for single-field slot `slot`.
pub(super) fn single_field_slot(slot: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("TMPLTDEF", 2)),
        format!("The single field slot '{slot}' can only contain a single field value."),
        span,
    )
}

/// `[TMPLTDEF1]` for a slot that a `modify` or `duplicate` of the rule's actions names on a
/// fact-address variable of a deftemplate pattern, when the deftemplate has no such slot,
/// and `[TMPLTDEF2]` when it gives a single-field slot no value, several, or one that is
/// never a single field (not when the actions rebind the variable).
pub(super) fn invalid_modify_slot(
    ces: &[CondElem],
    actions: &[Expr],
    env: &dyn super::ParseEnv,
    at: Span,
) -> Option<Diagnostic> {
    let mut addresses = Vec::new();
    address_patterns(ces, &mut addresses);
    let mut rebound = HashSet::default();
    for e in actions {
        super::special::visit(e, &mut |e| {
            if let ExprKind::Bind(b) = &e.kind {
                if let BindTarget::Local(v) = &b.target {
                    rebound.insert(v.text.clone());
                }
            }
        });
    }
    let mut found = None;
    for e in actions {
        super::special::visit(e, &mut |e| {
            let ExprKind::Call(call) = &e.kind else {
                return;
            };
            if found.is_some() || !matches!(call.name.text.as_str(), "modify" | "duplicate") {
                return;
            }
            let Some(ExprKind::Variable(var)) = call.args.first().map(|a| &a.kind) else {
                return;
            };
            if rebound.contains(var) {
                return;
            }
            let Some((_, relation)) = addresses.iter().find(|(v, _)| v == var) else {
                return;
            };
            let super::TemplateShape::Slots(slots) = env.template_shape(relation) else {
                return;
            };
            for arg in &call.args[1..] {
                let ExprKind::Call(slot) = &arg.kind else {
                    continue;
                };
                let Some(shape) = slots.iter().find(|s| s.name == slot.name.text) else {
                    found = Some(super::errors::invalid_slot(&slot.name.text, relation, at));
                    return;
                };
                // `=(f ...)` is one value: its mark is no value of its own.
                let values: Vec<&Expr> = (0..slot.args.len())
                    .filter(|&i| !is_value_call_mark(&slot.args, i))
                    .map(|i| &slot.args[i])
                    .collect();
                let single = match values.as_slice() {
                    [value] => !never_single_field(value, env),
                    _ => false,
                };
                if !shape.multi && !single {
                    found = Some(single_field_slot(&slot.name.text, at));
                    return;
                }
            }
        });
    }
    found
}

/// The fact-address variables of the patterns outside not, exists and forall, with the
/// relation each names.
fn address_patterns(ces: &[CondElem], out: &mut Vec<(String, String)>) {
    for ce in ces {
        match &ce.kind {
            CondElemKind::Pattern(p) => {
                if let Some(b) = &p.binding {
                    out.push((b.text.clone(), p.relation.text.clone()));
                }
            }
            CondElemKind::And(list) | CondElemKind::Logical(list) | CondElemKind::Or(list) => {
                address_patterns(list, out)
            }
            _ => {}
        }
    }
}
