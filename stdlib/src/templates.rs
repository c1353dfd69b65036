//! Deftemplate introspection: a template's slots and each slot's attributes (default,
//! cardinality, allowed values, range, types). An unknown template is reported and gives
//! FALSE; an unknown slot is an error that stops the evaluation, as in CLIPS.

use clipsx_lang::ast::AllowedKind;
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::facts::template::type_bits;
use clipsx_runtime::facts::{Slot, SlotDefault, TemplateId};
use clipsx_runtime::function::OnError;
use clipsx_runtime::{
    ArgTypes, Args, Environment, Eval, Frame, Multifield, Registry, Types, Value,
};

const SYMBOLS: ArgTypes = ArgTypes::all(Types::SYMBOL);

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "deftemplate-slot-names",
        Arity::exactly(1),
        SYMBOLS,
        slot_names,
    )
    .doc("a multifield of a deftemplate's slot names")
    .on_error(OnError::False);
    r.strict_typed(
        "deftemplate-slot-default-value",
        Arity::exactly(2),
        SYMBOLS,
        default_value,
    )
    .doc("the default value of a slot (evaluated now if dynamic)")
    .on_error(OnError::False);
    r.strict_typed(
        "deftemplate-slot-defaultp",
        Arity::exactly(2),
        SYMBOLS,
        |e, a| {
            with_slot(e, a, |_, s| {
                Value::symbol(match s.default {
                    SlotDefault::Value(_) => "static",
                    SlotDefault::Dynamic(_) => "dynamic",
                    SlotDefault::Required => "FALSE",
                })
            })
        },
    )
    .doc("static, dynamic, or FALSE for a slot with (default ?NONE)")
    .on_error(OnError::False);
    r.strict_typed(
        "deftemplate-slot-existp",
        Arity::exactly(2),
        SYMBOLS,
        slot_existp,
    )
    .doc("TRUE if the deftemplate has the slot")
    .on_error(OnError::False);
    r.strict_typed(
        "deftemplate-slot-multip",
        Arity::exactly(2),
        SYMBOLS,
        |e, a| with_slot(e, a, |_, s| Value::boolean(s.multi)),
    )
    .doc("TRUE if the slot is a multislot")
    .on_error(OnError::False);
    r.strict_typed(
        "deftemplate-slot-singlep",
        Arity::exactly(2),
        SYMBOLS,
        |e, a| with_slot(e, a, |_, s| Value::boolean(!s.multi)),
    )
    .doc("TRUE if the slot is a single-field slot")
    .on_error(OnError::False);
    r.strict_typed(
        "deftemplate-slot-cardinality",
        Arity::exactly(2),
        SYMBOLS,
        |e, a| with_slot_or_empty(e, a, |_, s| cardinality(s)),
    )
    .doc("a multislot's (min max) number of fields; () for a single-field slot")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed(
        "deftemplate-slot-allowed-values",
        Arity::exactly(2),
        SYMBOLS,
        |e, a| with_slot_or_empty(e, a, |_, s| allowed_values(s)),
    )
    .doc("the values a slot allows, or FALSE when it does not restrict them")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed(
        "deftemplate-slot-range",
        Arity::exactly(2),
        SYMBOLS,
        |e, a| with_slot_or_empty(e, a, |_, s| range(s)),
    )
    .doc("a numeric slot's (low high) range, or FALSE when it holds no numbers")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed(
        "deftemplate-slot-types",
        Arity::exactly(2),
        SYMBOLS,
        |e, a| with_slot_or_empty(e, a, |_, s| types(s)),
    )
    .doc("a multifield of the types a slot allows")
    .on_error(OnError::EmptyMultifield)
    .returns(Types::MULTIFIELD);
    r.strict_typed(
        "deftemplate-slot-facet-existp",
        Arity::exactly(3),
        SYMBOLS,
        no_facet,
    )
    .doc("TRUE if the slot has the user-defined facet (none are kept: FALSE)")
    .on_error(OnError::False);
    r.strict_typed(
        "deftemplate-slot-facet-value",
        Arity::exactly(3),
        SYMBOLS,
        no_facet,
    )
    .doc("the value of a user-defined facet of the slot (none are kept: FALSE)")
    .on_error(OnError::False);
}

fn symbols<'a>(names: impl IntoIterator<Item = &'a str>) -> Value {
    Value::Multifield(Multifield::new(
        names.into_iter().map(Value::symbol).collect(),
    ))
}

/// The template named by argument 1, or `None` after CLIPS's `[PRNTUTIL1]` report.
fn template(env: &mut Environment, args: &Args) -> Option<TemplateId> {
    let name = args.get(0).lexeme().unwrap_or_default();
    let found = env.find_template(name);
    if found.is_none() {
        // CLIPS reports it and goes on with FALSE.
        let _ = env.error(
            ErrorId::new("PRNTUTIL", 1),
            format!("Unable to find deftemplate '{name}'."),
        );
    }
    found
}

/// The slot named by argument 2 of the template named by argument 1.
fn slot(env: &mut Environment, args: &Args) -> Eval<Option<(TemplateId, usize)>> {
    let Some(id) = template(env, args) else {
        return Ok(None);
    };
    let slot_name = args.get(1).lexeme().unwrap_or_default();
    let t = env.templates().get(id);
    match t.slot_index(slot_name) {
        Some(i) => Ok(Some((id, i))),
        None => {
            let message = format!(
                "Invalid slot '{slot_name}' not defined in corresponding deftemplate '{}'.",
                t.name
            );
            Err(env.error(ErrorId::new("TMPLTDEF", 1), message))
        }
    }
}

/// `f` applied to the slot the arguments name; FALSE for an unknown template.
fn with_slot(env: &mut Environment, args: &Args, f: fn(&Environment, &Slot) -> Value) -> Eval {
    Ok(match slot(env, args)? {
        Some((id, i)) => f(env, &env.templates().get(id).slots[i]),
        None => Value::boolean(false),
    })
}

/// The facet functions: FALSE, reporting only an unknown template (an unknown slot simply
/// has no facets).
fn no_facet(env: &mut Environment, args: &Args) -> Eval {
    let _ = template(env, args);
    Ok(Value::boolean(false))
}

/// Like [`with_slot`], with an empty multifield for an unknown template (the functions whose
/// answer is a multifield).
fn with_slot_or_empty(
    env: &mut Environment,
    args: &Args,
    f: fn(&Environment, &Slot) -> Value,
) -> Eval {
    Ok(match slot(env, args)? {
        Some((id, i)) => f(env, &env.templates().get(id).slots[i]),
        None => Value::Multifield(Multifield::default()),
    })
}

fn slot_names(env: &mut Environment, args: &Args) -> Eval {
    let Some(id) = template(env, args) else {
        return Ok(Value::boolean(false));
    };
    let t = env.templates().get(id);
    Ok(symbols(t.slots.iter().map(|s| s.name.as_str())))
}

fn slot_existp(env: &mut Environment, args: &Args) -> Eval {
    let Some(id) = template(env, args) else {
        return Ok(Value::boolean(false));
    };
    let name = args.get(1).lexeme().unwrap_or_default();
    Ok(Value::boolean(
        env.templates().get(id).slot_index(name).is_some(),
    ))
}

fn default_value(env: &mut Environment, args: &Args) -> Eval {
    let Some((id, i)) = slot(env, args)? else {
        return Ok(Value::boolean(false));
    };
    let slot = &env.templates().get(id).slots[i];
    let multi = slot.multi;
    match slot.default.clone() {
        SlotDefault::Value(v) => Ok(v),
        SlotDefault::Required => Ok(Value::symbol("?NONE")),
        SlotDefault::Dynamic(exprs) => {
            let mut frame = Frame::new();
            let mut values = Vec::with_capacity(exprs.len());
            for expr in &exprs {
                values.push(env.eval(expr, &mut frame)?);
            }
            env.slot_value_for(id, i, multi, values)
        }
    }
}

/// `(min max)` with `+oo` for no maximum.
fn cardinality(s: &Slot) -> Value {
    if !s.multi {
        return Value::Multifield(Multifield::default());
    }
    let (lo, hi) = s.constraints.cardinality;
    Value::Multifield(Multifield::new(vec![
        Value::Integer(lo.unwrap_or(0)),
        hi.map_or_else(|| Value::symbol("+oo"), Value::Integer),
    ]))
}

fn allowed_values(s: &Slot) -> Value {
    let values: Vec<Value> = s
        .constraints
        .allowed
        .iter()
        .filter(|(kind, _)| *kind != AllowedKind::Classes)
        .flat_map(|(_, vs)| vs.iter().cloned())
        .collect();
    if values.is_empty() {
        Value::boolean(false)
    } else {
        Value::Multifield(Multifield::new(values))
    }
}

/// The slot's allowed type bits (all of them when it declares none).
fn type_set(s: &Slot) -> u16 {
    match s.constraints.types {
        0 => u16::MAX,
        t => t,
    }
}

fn range(s: &Slot) -> Value {
    if type_set(s) & (type_bits::INTEGER | type_bits::FLOAT) == 0 {
        return Value::boolean(false);
    }
    let (lo, hi) = &s.constraints.range;
    Value::Multifield(Multifield::new(vec![
        lo.clone().unwrap_or_else(|| Value::symbol("-oo")),
        hi.clone().unwrap_or_else(|| Value::symbol("+oo")),
    ]))
}

/// CLIPS's order of type names.
const TYPE_NAMES: [(u16, &str); 8] = [
    (type_bits::FLOAT, "FLOAT"),
    (type_bits::INTEGER, "INTEGER"),
    (type_bits::SYMBOL, "SYMBOL"),
    (type_bits::STRING, "STRING"),
    (type_bits::EXTERNAL_ADDRESS, "EXTERNAL-ADDRESS"),
    (type_bits::FACT_ADDRESS, "FACT-ADDRESS"),
    (type_bits::INSTANCE_ADDRESS, "INSTANCE-ADDRESS"),
    (type_bits::INSTANCE_NAME, "INSTANCE-NAME"),
];

fn types(s: &Slot) -> Value {
    let set = type_set(s);
    symbols(
        TYPE_NAMES
            .iter()
            .filter(|(bit, _)| set & bit != 0)
            .map(|(_, name)| *name),
    )
}
