//! Output: `printout`, `print`, `println`, and the logical-name checks the I/O functions share.

use clipsx_lang::ast::{Expr, ExprKind};
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::{Args, Environment, Eval, Frame, Registry, Types, Unwind, Value};

pub fn install(r: &mut Registry) {
    r.lazy("printout", Arity::at_least(1), printout)
        .doc("nothing; writes its arguments to a logical name (crlf, tab, vtab, ff as controls)")
        .returns(Types::VOID);
    r.lazy("print", Arity::ANY, |e, f, a| print(e, f, a, false))
        .doc("nothing; writes its arguments to stdout")
        .returns(Types::VOID);
    r.lazy("println", Arity::ANY, |e, f, a| print(e, f, a, true))
        .doc("nothing; writes its arguments and a newline to stdout")
        .returns(Types::VOID);
}

/// The text `printout` writes for one argument: `crlf`, `tab`, `vtab` and `ff` are control
/// characters; everything else is printed in its display form.
fn piece(value: &Value) -> String {
    match value {
        Value::Symbol(s) => match &**s {
            "crlf" => "\n".to_string(),
            "tab" => "\t".to_string(),
            "vtab" => "\x0b".to_string(),
            "ff" => "\x0c".to_string(),
            other => other.to_string(),
        },
        other => other.display().to_string(),
    }
}

fn output_text(values: &[Value]) -> String {
    values.iter().map(piece).collect()
}

/// The text of a logical-name value: a symbol, string, instance name or number.
pub fn logical_name(value: &Value) -> Option<String> {
    match value {
        Value::Symbol(s) | Value::String(s) | Value::InstanceName(s) => Some(s.to_string()),
        Value::Integer(i) => Some(i.to_string()),
        Value::Float(f) => Some(clipsx_lang::number::format_float(*f)),
        _ => None,
    }
}

pub const NAME_TYPES: &str = "integer, float, symbol, string, or instance name";

/// `[IOFUN1]`: a value that cannot be a logical name, met at run time. (When the argument is
/// a call whose result type is known, CLIPS's reader already refuses it with `[ARGACCES2]`;
/// the builtins that only see values report that instead.)
pub fn illegal_name(env: &mut Environment, function: &str) -> Unwind {
    env.error(
        ErrorId::new("IOFUN", 1),
        format!("Illegal logical name used for '{function}' function."),
    )
}

/// `[ROUTER1]`, for a logical name no router recognizes.
pub fn unrecognized(env: &mut Environment, name: &str) -> Unwind {
    env.error(
        ErrorId::new("ROUTER", 1),
        format!("Logical name '{name}' was not recognized by any routers."),
    )
}

/// Where output for argument `i` goes: `Ok(Some(None))` for `nil` (nowhere),
/// `Ok(Some(Some(router)))`, or `Ok(None)` when no router recognizes the name (reported).
pub fn output_name(env: &mut Environment, args: &Args, i: usize) -> Eval<Option<Option<String>>> {
    let Some(name) = logical_name(args.get(i)) else {
        return Err(env.type_error(args, i, NAME_TYPES));
    };
    Ok(match name.as_str() {
        "nil" => Some(None),
        "t" => Some(Some("stdout".to_string())),
        _ if env.is_output_router(&name) => Some(Some(name)),
        _ => {
            unrecognized(env, &name);
            None
        }
    })
}

/// `(printout <logical-name> <expr>*)`. Each argument is written as soon as it is evaluated,
/// as CLIPS does, so the text before a failing argument is still printed. An unknown logical
/// name is reported and the call does nothing (evaluation goes on, as in CLIPS).
fn printout(env: &mut Environment, frame: &mut Frame, exprs: &[Expr]) -> Eval {
    let first = env.eval(&exprs[0], frame)?;
    if logical_name(&first).is_none() && !matches!(exprs[0].kind, ExprKind::Call(_)) {
        return Err(illegal_name(env, "printout"));
    }
    let args = Args::one("printout", first);
    let router = match output_name(env, &args, 0)? {
        Some(router) => router,
        None => return Ok(Value::Void),
    };
    for expr in &exprs[1..] {
        let value = env.eval(expr, frame)?;
        if let Some(router) = &router {
            env.write(router, &piece(&value));
        }
    }
    Ok(Value::Void)
}

/// `(print <expr>*)` and `(println <expr>*)`: like `(printout t ...)`, each argument written
/// as it is evaluated. When one fails, the rest are not printed but `println` still ends the
/// line, as CLIPS does.
fn print(env: &mut Environment, frame: &mut Frame, exprs: &[Expr], newline: bool) -> Eval {
    let mut result = Ok(Value::Void);
    for expr in exprs {
        match env.eval_args(std::slice::from_ref(expr), frame) {
            Ok(values) => env.write("stdout", &output_text(&values)),
            Err(e) => {
                result = Err(e);
                break;
            }
        }
    }
    if newline {
        env.write("stdout", "\n");
    }
    result
}
