//! Behaviour switches: `set-fact-duplication`, `get-fact-duplication`, `set-reset-globals`,
//! `get-reset-globals`, `set-dynamic-constraint-checking`, `get-dynamic-constraint-checking`,
//! `set-sequence-operator-recognition`, `get-sequence-operator-recognition`, `conserve-mem`.
//! Each `set-` function returns the previous value; any value but FALSE turns the switch on.
//! (CLIPS 6.4 has no `set-static-constraint-checking`: literal values are always checked.)

use clipsx_lang::diagnostic::{Diagnostic, ErrorId};
use clipsx_lang::Arity;
use clipsx_runtime::facts::template::violation;
use clipsx_runtime::facts::FactId;
use clipsx_runtime::function::OnError;
use clipsx_runtime::settings::Settings;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Unwind, Value};

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "conserve-mem",
        Arity::exactly(1),
        ArgTypes::all(Types::SYMBOL),
        conserve_mem,
    )
    .doc("nothing; on: constructs defined from then on keep no pretty-printed text (off: they do)")
    .returns(Types::VOID);
    r.strict(
        "set-sequence-operator-recognition",
        Arity::exactly(1),
        |e, a| set(e, a, |s| &mut s.sequence_operator_recognition),
    )
    .doc("the previous setting; TRUE makes calls read from then on splice $?x arguments")
    .on_error(OnError::False);
    r.strict(
        "get-sequence-operator-recognition",
        Arity::exactly(0),
        |e, _| Ok(Value::boolean(e.settings.sequence_operator_recognition)),
    )
    .doc("TRUE when $?x arguments of calls being read are spliced into the call");
    r.strict("set-fact-duplication", Arity::exactly(1), |e, a| {
        set(e, a, |s| &mut s.fact_duplication)
    })
    .doc("the previous fact-duplication setting; TRUE lets equal facts be asserted")
    .on_error(OnError::False);
    r.strict("get-fact-duplication", Arity::exactly(0), |e, _| {
        Ok(Value::boolean(e.settings.fact_duplication))
    })
    .doc("TRUE when asserting a fact equal to an existing one makes a new fact");
    r.strict("set-reset-globals", Arity::exactly(1), |e, a| {
        set(e, a, |s| &mut s.reset_globals)
    })
    .doc("the previous reset-globals setting; FALSE makes (reset) leave defglobals alone")
    .on_error(OnError::False);
    r.strict("get-reset-globals", Arity::exactly(0), |e, _| {
        Ok(Value::boolean(e.settings.reset_globals))
    })
    .doc("TRUE when (reset) restores the defglobals' initial values");
    r.strict(
        "set-dynamic-constraint-checking",
        Arity::exactly(1),
        |e, a| set(e, a, |s| &mut s.dynamic_constraint_checking),
    )
    .doc("the previous setting; TRUE checks run-time slot values against their constraints")
    .on_error(OnError::False);
    r.strict(
        "get-dynamic-constraint-checking",
        Arity::exactly(0),
        |e, _| Ok(Value::boolean(e.settings.dynamic_constraint_checking)),
    )
    .doc("TRUE when slot values computed at run time are checked against their constraints");
}

fn set(env: &mut Environment, args: &Args, switch: fn(&mut Settings) -> &mut bool) -> Eval {
    let slot = switch(&mut env.settings);
    let old = *slot;
    *slot = args.get(0).is_true();
    Ok(Value::boolean(old))
}

/// With dynamic constraint checking on, the first slot of fact `id` whose value breaks its
/// constraints is reported as CLIPS does (`[CSTRNCHK1]`), and evaluation stops; the fact
/// stays asserted, as in CLIPS.
pub fn check_fact(env: &mut Environment, id: FactId) -> Eval<()> {
    if !env.settings.dynamic_constraint_checking {
        return Ok(());
    }
    let Some(fact) = env.facts().get(id).cloned() else {
        return Ok(());
    };
    let template = env.templates().get(fact.template);
    if template.implied {
        return Ok(());
    }
    let problem = template
        .slots
        .iter()
        .zip(&fact.fields)
        .find_map(|(slot, value)| {
            slot_violation(&slot.constraints, value).map(|p| (slot.name.clone(), value, p))
        });
    let Some((slot, value, problem)) = problem else {
        return Ok(());
    };
    let message = format!(
        "Slot value {} found in fact f-{} {problem} for slot '{slot}'.",
        value.listing_form(),
        id.0
    );
    let diag = Diagnostic::error(
        Some(ErrorId::new("CSTRNCHK", 1)),
        message,
        Default::default(),
    );
    env.report(&diag);
    // CLIPS halts what runs with the WARNING form of [PRCCODE4], after an empty line.
    env.halt_with_warning(true);
    Err(Unwind::Error)
}

/// How a slot's value (a multislot's multifield, or one field) breaks its constraints.
fn slot_violation(c: &clipsx_runtime::facts::Constraints, value: &Value) -> Option<String> {
    let Value::Multifield(m) = value else {
        return violation(c, value);
    };
    let n = m.len() as i64;
    let (low, high) = c.cardinality;
    if low.is_some_and(|l| n < l) || high.is_some_and(|h| n > h) {
        return Some("does not satisfy the cardinality restrictions".into());
    }
    m.as_slice().iter().find_map(|v| violation(c, v))
}

/// `(conserve-mem on|off)`.
fn conserve_mem(env: &mut Environment, args: &Args) -> Eval {
    let on = match args.get(0) {
        Value::Symbol(s) if &**s == "on" => true,
        Value::Symbol(s) if &**s == "off" => false,
        Value::Symbol(_) => {
            return Err(env.type_error(args, 0, "symbol with value on or off"));
        }
        _ => return Err(env.type_error(args, 0, "symbol")),
    };
    env.settings.conserve_memory = on;
    Ok(Value::Void)
}
