//! Strings and symbols.

use crate::args::lexeme;
use clipsx_lang::Arity;
use clipsx_runtime::{Args, Environment, Eval, Registry, Value};

pub fn install(r: &mut Registry) {
    r.strict("str-cat", Arity::ANY, |e, a| concatenate(e, a).map(|s| Value::string(&s)));
    r.strict("sym-cat", Arity::ANY, |e, a| concatenate(e, a).map(|s| Value::symbol(&s)));
    r.strict("str-length", Arity::exactly(1), str_length);
    r.strict("upcase", Arity::exactly(1), |e, a| case(e, a, str::to_uppercase));
    r.strict("lowcase", Arity::exactly(1), |e, a| case(e, a, str::to_lowercase));
}

const CONCATENABLE: &str = "integer, float, symbol, string, or instance name";

/// The arguments' texts joined; multifields are refused, as in CLIPS.
fn concatenate(env: &mut Environment, args: &Args) -> Eval<String> {
    let mut out = String::new();
    for (i, v) in args.values.iter().enumerate() {
        match v {
            Value::Multifield(_) | Value::Void => return Err(env.type_error(args, i, CONCATENABLE)),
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
