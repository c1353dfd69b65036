//! Equality, logic and type predicates.

use clipsx_lang::ast::Expr;
use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Frame, Registry, Types, Value};

pub fn install(r: &mut Registry) {
    r.strict("eq", Arity::at_least(2), |_, a| {
        Ok(Value::boolean(
            a.values[1..].iter().all(|v| *v == a.values[0]),
        ))
    })
    .doc("TRUE if every other argument is identical (type and value) to the first");
    r.strict("neq", Arity::at_least(2), |_, a| {
        Ok(Value::boolean(
            a.values[1..].iter().all(|v| *v != a.values[0]),
        ))
    })
    .doc("TRUE if no other argument is identical to the first");
    r.strict("not", Arity::exactly(1), |_, a| {
        Ok(Value::boolean(!a.get(0).is_true()))
    })
    .doc("TRUE if the argument is FALSE")
    .on_error(OnError::False);
    r.lazy("and", Arity::at_least(2), and)
        .doc("TRUE if no argument is FALSE (stops at the first that is)")
        .on_error(OnError::False);
    r.lazy("or", Arity::at_least(2), or)
        .doc("TRUE if some argument is not FALSE (stops at the first)")
        .on_error(OnError::False);
    r.strict("numberp", Arity::exactly(1), |_, a| {
        Ok(Value::boolean(matches!(
            a.get(0),
            Value::Integer(_) | Value::Float(_)
        )))
    })
    .doc("TRUE for an integer or float")
    .on_error(OnError::False);
    r.strict("integerp", Arity::exactly(1), |_, a| {
        Ok(Value::boolean(matches!(a.get(0), Value::Integer(_))))
    })
    .doc("TRUE for an integer")
    .on_error(OnError::False);
    r.strict("floatp", Arity::exactly(1), |_, a| {
        Ok(Value::boolean(matches!(a.get(0), Value::Float(_))))
    })
    .doc("TRUE for a float")
    .on_error(OnError::False);
    r.strict("symbolp", Arity::exactly(1), |_, a| {
        Ok(Value::boolean(matches!(a.get(0), Value::Symbol(_))))
    })
    .doc("TRUE for a symbol")
    .on_error(OnError::False);
    r.strict("stringp", Arity::exactly(1), |_, a| {
        Ok(Value::boolean(matches!(a.get(0), Value::String(_))))
    })
    .doc("TRUE for a string")
    .on_error(OnError::False);
    r.strict("lexemep", Arity::exactly(1), |_, a| {
        Ok(Value::boolean(matches!(
            a.get(0),
            Value::Symbol(_) | Value::String(_)
        )))
    })
    .doc("TRUE for a symbol or string")
    .on_error(OnError::False);
    r.strict("multifieldp", Arity::exactly(1), |_, a| {
        Ok(Value::boolean(matches!(a.get(0), Value::Multifield(_))))
    })
    .doc("TRUE for a multifield")
    .on_error(OnError::False);
    r.strict("fact-addressp", Arity::exactly(1), |_, a| {
        Ok(Value::boolean(matches!(
            a.get(0),
            Value::Fact(_) | Value::DummyFact
        )))
    })
    .doc("TRUE for a fact address (of a retracted fact too)")
    .on_error(OnError::False);
    r.strict("external-addressp", Arity::exactly(1), |_, a| {
        Ok(Value::boolean(matches!(a.get(0), Value::NullPointer)))
    })
    .doc("TRUE for an external address (the only one clipsx has: the NULL pointer an EXTERNAL-ADDRESS slot gets by default)")
    .on_error(OnError::False);
    r.strict("type", Arity::exactly(1), type_of)
        .doc("the type of the argument, as a symbol");
    r.strict_typed("evenp", Arity::exactly(1), INTEGER, |_, a| {
        Ok(Value::boolean(
            matches!(a.get(0), Value::Integer(i) if i % 2 == 0),
        ))
    })
    .doc("TRUE for an even integer")
    .on_error(OnError::False);
    r.strict_typed("oddp", Arity::exactly(1), INTEGER, |_, a| {
        Ok(Value::boolean(
            matches!(a.get(0), Value::Integer(i) if i % 2 != 0),
        ))
    })
    .doc("TRUE for an odd integer")
    .on_error(OnError::False);
}

const INTEGER: ArgTypes = ArgTypes::all(Types::INTEGER);

/// `(and ...)`: FALSE at the first false argument, whose followers are not evaluated.
fn and(env: &mut Environment, frame: &mut Frame, args: &[Expr]) -> Eval {
    for arg in args {
        if !env.eval(arg, frame)?.is_true() {
            return Ok(Value::boolean(false));
        }
    }
    Ok(Value::boolean(true))
}

/// `(or ...)`: TRUE at the first true argument.
fn or(env: &mut Environment, frame: &mut Frame, args: &[Expr]) -> Eval {
    for arg in args {
        if env.eval(arg, frame)?.is_true() {
            return Ok(Value::boolean(true));
        }
    }
    Ok(Value::boolean(false))
}

fn type_of(_: &mut Environment, args: &Args) -> Eval {
    Ok(Value::symbol(args.get(0).type_name()))
}
