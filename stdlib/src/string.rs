//! Strings and symbols.

use crate::args::lexeme;
use clipsx_lang::Arity;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Value};

pub fn install(r: &mut Registry) {
    let lexeme = ArgTypes::all(Types::LEXEME.or(Types::INSTANCE_NAME));
    let field = ArgTypes::all(Types::NUMBER.or(Types::LEXEME).or(Types::INSTANCE_NAME));
    r.strict_typed("str-cat", Arity::ANY, field, |e, a| {
        concatenate(e, a).map(|s| Value::string(&s))
    });
    r.strict_typed("sym-cat", Arity::ANY, field, |e, a| {
        concatenate(e, a).map(|s| Value::symbol(&s))
    });
    r.strict_typed("str-length", Arity::exactly(1), lexeme, str_length);
    r.strict_typed("upcase", Arity::exactly(1), lexeme, |e, a| {
        case(e, a, str::to_uppercase)
    });
    r.strict_typed("lowcase", Arity::exactly(1), lexeme, |e, a| {
        case(e, a, str::to_lowercase)
    });
}

const CONCATENABLE: &str = "integer, float, symbol, string, or instance name";

/// The arguments' texts joined; multifields are refused, as in CLIPS.
fn concatenate(env: &mut Environment, args: &Args) -> Eval<String> {
    let mut out = String::new();
    for (i, v) in args.values.iter().enumerate() {
        match v {
            Value::Multifield(_) | Value::Void => {
                return Err(env.type_error(args, i, CONCATENABLE))
            }
            Value::InstanceName(s) => out.push_str(s),
            other => out.push_str(&other.display().to_string()),
        }
    }
    Ok(out)
}

fn str_length(env: &mut Environment, args: &Args) -> Eval {
    let s = lexeme(env, args, 0, "symbol, string, or instance name")?;
    Ok(Value::Integer(s.chars().count() as i64))
}

/// `upcase`/`lowcase` keep the argument's type.
fn case(env: &mut Environment, args: &Args, f: fn(&str) -> String) -> Eval {
    let s = lexeme(env, args, 0, "symbol, string, or instance name")?;
    let changed = f(s);
    Ok(match args.get(0) {
        Value::Symbol(_) => Value::symbol(&changed),
        Value::InstanceName(_) => Value::InstanceName(changed.as_str().into()),
        _ => Value::string(&changed),
    })
}
