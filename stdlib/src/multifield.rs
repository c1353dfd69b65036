//! Multifield values.

use crate::args::integer;
use clipsx_lang::Arity;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Multifield, Registry, Types, Value};

pub fn install(r: &mut Registry) {
    r.strict("create$", Arity::ANY, create);
    r.strict_typed(
        "length$",
        Arity::exactly(1),
        ArgTypes::all(Types::MULTIFIELD),
        length,
    );
    r.strict_typed(
        "nth$",
        Arity::exactly(2),
        ArgTypes {
            default: Types::MULTIFIELD,
            each: &[Types::INTEGER],
        },
        nth,
    );
}

/// `(create$ ...)`: its arguments' fields, multifields spliced in.
fn create(_: &mut Environment, args: &Args) -> Eval {
    let mut fields = Vec::with_capacity(args.len());
    for v in &args.values {
        match v {
            Value::Multifield(m) => fields.extend(m.as_slice().iter().cloned()),
            Value::Void => {}
            other => fields.push(other.clone()),
        }
    }
    Ok(Value::Multifield(Multifield::new(fields)))
}

fn length(env: &mut Environment, args: &Args) -> Eval {
    match args.get(0) {
        Value::Multifield(m) => Ok(Value::Integer(m.len() as i64)),
        _ => Err(env.type_error(args, 0, "multifield")),
    }
}

/// `(nth$ <index> <multifield>)`: the field, or `nil` when the index is out of range.
fn nth(env: &mut Environment, args: &Args) -> Eval {
    let index = integer(env, args, 0)?;
    let Value::Multifield(m) = args.get(1) else {
        return Err(env.type_error(args, 1, "multifield"));
    };
    let field = usize::try_from(index)
        .ok()
        .and_then(|i| i.checked_sub(1))
        .and_then(|i| m.as_slice().get(i));
    Ok(field.cloned().unwrap_or_else(|| Value::symbol("nil")))
}
