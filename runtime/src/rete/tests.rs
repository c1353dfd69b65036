//! Matcher scenarios built without the reader: patterns are written as compiled steps, facts
//! asserted and retracted directly, and the agenda checked.

use super::compile::*;
use crate::env::Environment;
use crate::router::SharedCapture;
use crate::value::{Multifield, Value};
use clipsx_lang::ast::Literal;
use std::sync::Arc;

/// A field of an ordered pattern in these tests.
enum F {
    Const(i64),
    Bind(&'static str),
    /// Equal to a variable bound by an earlier pattern.
    Same(&'static str),
}

fn pattern(relation: &str, fields: &[F]) -> PatternStep {
    let mut constraints = Vec::new();
    let mut joins = Vec::new();
    let mut binds = Vec::new();
    for (i, f) in fields.iter().enumerate() {
        let alternatives = match f {
            F::Const(c) => vec![vec![FieldTest::Constant(Literal::Integer(*c), false)]],
            F::Bind(name) => {
                binds.push((std::sync::Arc::<str>::from(*name), i));
                Vec::new()
            }
            F::Same(name) => {
                joins.push(JoinTest::Equal {
                    capture: i,
                    var: name.to_string(),
                    negated: false,
                });
                Vec::new()
            }
        };
        constraints.push(FieldConstraint {
            multi: false,
            require: Vec::new(),
            alternatives,
            capture: i,
        });
    }
    PatternStep {
        alpha: AlphaPattern {
            relation: relation.to_string(),
            slots: vec![SlotMatch {
                slot: 0,
                multi_slot: true,
                constraints,
            }],
            captures: fields.len(),
            locals: binds.clone(),
            free_from: fields.len(),
        },
        joins,
        address: None,
        binds,
        logical: false,
        secondary: Vec::new(),
    }
}

fn env() -> (Environment, SharedCapture) {
    let mut env = Environment::new_raw();
    let out = SharedCapture::default();
    env.set_output(Box::new(out.clone()));
    (env, out)
}

fn rule(env: &mut Environment, name: &str, steps: Vec<Step>) {
    for step in &steps {
        if let Step::Pattern(p) | Step::Not(p) | Step::Exists(p) = step {
            env.implied_template(&p.alpha.relation);
        }
    }
    let head = super::RuleHead {
        rule: Arc::from(name),
        module: crate::modules::ModuleId::MAIN,
        salience: 0,
        salience_expr: None,
        auto_focus: false,
        actions: Arc::new(Vec::new()),
    };
    env.add_rule_nets(head, vec![Disjunct { steps, vars: None }]);
}

fn assert(env: &mut Environment, relation: &str, fields: &[i64]) -> crate::facts::FactId {
    let t = env.implied_template(relation);
    let values = fields.iter().map(|v| Value::Integer(*v)).collect();
    env.assert_fact(t, vec![Value::Multifield(Multifield::new(values))])
}

/// Rule `r`: `(p ?x) (q ?x)`, whose second join has a left index on `?x`.
fn pair_rule(env: &mut Environment) {
    rule(
        env,
        "r",
        vec![
            Step::Pattern(pattern("p", &[F::Bind("x")])),
            Step::Pattern(pattern("q", &[F::Same("x")])),
        ],
    );
}

/// The agenda as `rule: basis` lines, in firing order.
fn agenda(env: &Environment) -> Vec<String> {
    env.agenda()
        .iter()
        .map(|a| format!("{}: {}", a.rule, env.activation_basis_text(a)))
        .collect()
}

#[test]
fn a_join_pairs_left_and_right_in_either_order_and_retraction_removes_pairs() {
    let (mut env, _) = env();
    pair_rule(&mut env);
    let p1 = assert(&mut env, "p", &[1]);
    assert(&mut env, "q", &[1]); // right activation finds the left token
    assert(&mut env, "q", &[2]); // no partner
    assert(&mut env, "p", &[2]); // left activation finds the right match
    assert_eq!(agenda(&env), ["r: f-4,f-3", "r: f-1,f-2"]);
    env.retract_fact(p1);
    assert_eq!(agenda(&env), ["r: f-4,f-3"]);
}

#[test]
fn not_blocks_and_unblocks() {
    let (mut env, _) = env();
    rule(
        &mut env,
        "n",
        vec![
            Step::Pattern(pattern("a", &[F::Bind("x")])),
            Step::Not(pattern("b", &[F::Same("x")])),
        ],
    );
    assert(&mut env, "a", &[1]);
    assert_eq!(agenda(&env), ["n: f-1,*"]);
    let b = assert(&mut env, "b", &[1]);
    assert!(agenda(&env).is_empty(), "a matching b blocks the token");
    assert(&mut env, "b", &[2]);
    env.retract_fact(b);
    assert_eq!(
        agenda(&env),
        ["n: f-1,*"],
        "the last blocker gone, the token passes again"
    );
}

#[test]
fn exists_passes_once_for_many_matches() {
    let (mut env, _) = env();
    rule(
        &mut env,
        "e",
        vec![Step::Exists(pattern("b", &[F::Bind("y")]))],
    );
    let b1 = assert(&mut env, "b", &[1]);
    let b2 = assert(&mut env, "b", &[2]);
    assert_eq!(agenda(&env), ["e: *"]);
    env.retract_fact(b1);
    assert_eq!(agenda(&env), ["e: *"]);
    env.retract_fact(b2);
    assert!(agenda(&env).is_empty());
}

#[test]
fn rules_share_a_common_prefix_and_fire_in_clips_order() {
    let (mut env, _) = env();
    let p = || Step::Pattern(pattern("p", &[F::Bind("x")]));
    let q = || Step::Pattern(pattern("q", &[]));
    rule(
        &mut env,
        "A",
        vec![p(), q(), Step::Pattern(pattern("r", &[]))],
    );
    rule(
        &mut env,
        "B",
        vec![p(), q(), Step::Pattern(pattern("s", &[]))],
    );
    assert_eq!(env.matcher.joins.len(), 4, "p and q joins are shared");
    env.set_strategy(crate::agenda::Strategy::Breadth);
    assert(&mut env, "p", &[1]);
    assert(&mut env, "p", &[2]);
    assert(&mut env, "r", &[]);
    assert(&mut env, "s", &[]);
    assert(&mut env, "q", &[]);
    // The outer loop is over left tokens (newest first), the inner over the children.
    assert_eq!(
        agenda(&env),
        [
            "B: f-2,f-5,f-4",
            "A: f-2,f-5,f-3",
            "B: f-1,f-5,f-4",
            "A: f-1,f-5,f-3"
        ]
    );
}

#[test]
fn a_rule_added_later_matches_the_facts_already_there() {
    let (mut env, _) = env();
    assert(&mut env, "a", &[1]);
    assert(&mut env, "a", &[2]);
    rule(
        &mut env,
        "late",
        vec![Step::Pattern(pattern("a", &[F::Const(2)]))],
    );
    assert_eq!(agenda(&env), ["late: f-2"]);
}

#[test]
fn retracting_every_fact_empties_the_memories_and_arenas() {
    let (mut env, _) = env();
    rule(
        &mut env,
        "r",
        vec![
            Step::Pattern(pattern("p", &[F::Bind("x")])),
            Step::Not(pattern("q", &[F::Same("x")])),
        ],
    );
    let mut facts = Vec::new();
    for i in 0..5_000 {
        facts.push(assert(&mut env, "p", &[i]));
        facts.push(assert(&mut env, "q", &[i * 2]));
    }
    assert_eq!(env.agenda().len(), 2_500);
    assert!(env.matcher.tokens.span() > 5_000);
    // Retracted oldest first, so the arenas' tails empty last.
    for f in facts {
        env.retract_fact(f);
    }
    assert!(env.agenda().is_empty());
    assert_eq!(env.matcher.tokens.span(), 1, "only the root token is left");
    assert_eq!(env.matcher.matches.span(), 0);
    assert!(env.matcher.matches_by_fact.capacity() < 1_000);
    for join in &env.matcher.joins {
        assert!(join.memory.is_empty());
    }
}

#[test]
fn removing_a_rule_prunes_the_joins_only_it_used_and_keeps_the_shared_prefix() {
    let (mut env, _) = env();
    let p = || Step::Pattern(pattern("p", &[F::Bind("x")]));
    let q = || Step::Pattern(pattern("q", &[F::Same("x")]));
    let not_r = || Step::Not(pattern("r", &[F::Same("x")]));
    rule(&mut env, "keep", vec![p(), q()]);
    rule(&mut env, "drop", vec![p(), q(), not_r()]);
    for i in 0..3 {
        assert(&mut env, "p", &[i]);
        assert(&mut env, "q", &[i]);
    }
    // Root, three (p) tokens, three (p q) tokens, three (p q not r) tokens.
    assert_eq!(env.matcher.tokens.len(), 10);
    env.remove_rule_nets("drop");
    assert_eq!(env.matcher.tokens.len(), 7);
    assert_eq!(
        agenda(&env),
        ["keep: f-5,f-6", "keep: f-3,f-4", "keep: f-1,f-2"]
    );
    // The pruned not-join no longer reacts; the shared prefix still does.
    assert(&mut env, "r", &[1]);
    assert(&mut env, "p", &[9]);
    assert(&mut env, "q", &[9]);
    assert_eq!(env.matcher.tokens.len(), 9);
    assert_eq!(agenda(&env).len(), 4);
    // A rule defined again afterwards builds what it needs anew.
    rule(&mut env, "drop", vec![p(), q(), not_r()]);
    assert_eq!(
        agenda(&env)
            .iter()
            .filter(|a| a.starts_with("drop"))
            .count(),
        3
    );
}

#[test]
fn a_token_stays_small() {
    // Every partial match is one of these; what only negations need is boxed apart.
    assert!(std::mem::size_of::<super::Token>() <= 120);
}

#[test]
fn left_indexes_keep_their_room_during_a_run_and_give_it_back_after() {
    let (mut env, _) = env();
    pair_rule(&mut env);
    let capacity = |env: &Environment| -> usize {
        env.matcher
            .joins
            .iter()
            .filter_map(|j| j.left_index.as_ref())
            .map(|ix| ix.capacity())
            .sum()
    };
    let fill = |env: &mut Environment| -> Vec<crate::facts::FactId> {
        (0..2000).map(|i| assert(env, "p", &[i])).collect()
    };
    // Outside a run, an emptied index shrinks as it empties.
    for id in fill(&mut env) {
        env.retract_fact(id);
    }
    let shrunk = capacity(&env);
    assert!(
        shrunk <= 128,
        "capacity {shrunk} after emptying outside a run"
    );
    // Inside one it keeps its room, so that the next wave does not rehash its way up...
    env.matcher.run_started();
    let ids = fill(&mut env);
    for id in ids {
        env.retract_fact(id);
    }
    // (What `capacity` says falls as removals leave tombstones, but the table is the size
    // it grew to.)
    assert!(
        capacity(&env) > 1000,
        "capacity {} during the run",
        capacity(&env)
    );
    // ...and gives it back when the run ends.
    env.matcher.runs_ended();
    assert!(
        capacity(&env) <= 128,
        "capacity {} after the run",
        capacity(&env)
    );
}
