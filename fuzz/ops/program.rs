//! The `ops` fuzz target's interpreter, shared with `tests/fuzz_regressions.rs`: bytes become a
//! sequence of assert / retract / modify / duplicate / run / reset / set-strategy operations on
//! a fixed rule set that joins, negates, tests existence and derives facts under `logical`.
//! After every run to completion the engine must be quiet (a second run fires nothing) and
//! truth maintenance must hold: a `(derived I)` fact exists exactly when some `item` with id
//! I and a positive v does. Any panic, or a broken invariant, is a finding.

use clipsx_runtime::{Environment, Value};

/// The rule set every operation sequence runs against.
pub const RULES: &str = "
(deftemplate item (slot id) (slot v (default 0)))
(defrule derive (logical (item (id ?i) (v ?v&:(> ?v 0)))) => (assert (derived ?i)))
(defrule pair (item (id ?a) (v ?v)) (item (id ?b&~?a) (v ?v)) => (assert (same-v ?a ?b)))
(defrule lonely (item (id ?i)) (not (marker ?i)) =>)
(defrule any-marker (exists (marker ?)) =>)
(defrule consume ?m <- (marker ?i) (item (id ?i) (v 3)) => (retract ?m))
";

const STRATEGIES: [&str; 7] = [
    "depth",
    "breadth",
    "simplicity",
    "complexity",
    "lex",
    "mea",
    "random",
];

/// Runs the operations `data` encodes (two bytes each) on a fresh environment made by
/// `environment`; `Err` says which invariant broke after which operation.
pub fn run_ops(mut env: Environment, data: &[u8]) -> Result<(), String> {
    if !env.load_str(RULES) {
        return Err("the rule set does not load".into());
    }
    env.reset();
    for (step, pair) in data.chunks(2).enumerate() {
        let (op, arg) = (pair[0], *pair.get(1).unwrap_or(&0));
        let command = match op % 8 {
            0 => format!("(assert (item (id {}) (v {})))", arg % 8, (arg / 8) % 4),
            1 => match nth_fact(&env, arg) {
                Some(i) => format!("(retract {i})"),
                None => continue,
            },
            2 => match nth_fact(&env, arg) {
                Some(i) => format!("(modify {i} (v {}))", arg % 4),
                None => continue,
            },
            3 => format!("(assert (marker {}))", arg % 8),
            4 => format!("(run {})", arg % 4),
            5 => "(reset)".to_string(),
            6 => match nth_fact(&env, arg) {
                Some(i) => format!("(duplicate {i} (id {}))", arg % 8),
                None => continue,
            },
            _ => format!("(set-strategy {})", STRATEGIES[arg as usize % 7]),
        };
        env.eval_str(&command);
        if op % 8 == 4 && arg % 4 == 0 {
            // (run 0) runs nothing: run to completion instead and check the invariants.
            env.run(None);
            check_quiet(&mut env).map_err(|e| format!("after op {step} {command}: {e}"))?;
            check_truth_maintenance(&env).map_err(|e| format!("after op {step} {command}: {e}"))?;
        }
    }
    env.run(None);
    check_quiet(&mut env)?;
    check_truth_maintenance(&env)
}

/// The index of the fact `arg` picks among those present, leaving out the derived facts:
/// retracting one by hand is allowed and keeps it retracted while its support stays, which
/// the truth-maintenance check would take for a fault.
fn nth_fact(env: &Environment, arg: u8) -> Option<u64> {
    let candidates: Vec<u64> = env
        .facts()
        .iter()
        .filter(|f| env.fact_relation(f.id) != Some("derived"))
        .map(|f| f.id.0)
        .collect();
    match candidates.len() {
        0 => None,
        n => Some(candidates[arg as usize % n]),
    }
}

fn check_quiet(env: &mut Environment) -> Result<(), String> {
    match env.run(None) {
        0 => Ok(()),
        n => Err(format!("a second run fired {n} rules")),
    }
}

fn check_truth_maintenance(env: &Environment) -> Result<(), String> {
    let mut supported = Vec::new();
    let mut derived = Vec::new();
    for fact in env.facts().iter() {
        match env.fact_relation(fact.id) {
            Some("item") => {
                if let (Some(Value::Integer(i)), Some(Value::Integer(v))) =
                    (env.fact_slot(fact.id, "id"), env.fact_slot(fact.id, "v"))
                {
                    if v > 0 {
                        supported.push(i);
                    }
                }
            }
            Some("derived") => match fact.fields.first() {
                Some(Value::Multifield(m)) => match m.as_slice().first() {
                    Some(Value::Integer(i)) => derived.push(*i),
                    other => return Err(format!("a derived fact holds {other:?}")),
                },
                other => return Err(format!("a derived fact holds {other:?}")),
            },
            _ => {}
        }
    }
    supported.sort_unstable();
    supported.dedup();
    derived.sort_unstable();
    if supported != derived {
        return Err(format!(
            "derived facts {derived:?}, but items with v > 0 have ids {supported:?}"
        ));
    }
    Ok(())
}
