//! Output: `printout`, `print`, `println`, and the logical-name checks the I/O functions share.

use clipsx_lang::ast::Expr;
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::{Args, Environment, Eval, Frame, Registry, Unwind, Value};

pub fn install(r: &mut Registry) {
    r.lazy("printout", Arity::at_least(1), printout)
        .doc("nothing; writes its arguments to a logical name (crlf, tab, vtab, ff as controls)");
    r.strict("print", Arity::ANY, print)
        .doc("nothing; writes its arguments to stdout");
    r.strict("println", Arity::ANY, println)
        .doc("nothing; writes its arguments and a newline to stdout");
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

const NAME_TYPES: &str = "integer, float, symbol, string, or instance name";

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
/// as CLIPS does, so the text before a failing argument is still printed.
fn printout(env: &mut Environment, frame: &mut Frame, exprs: &[Expr]) -> Eval {
    let first = env.eval(&exprs[0], frame)?;
    let args = Args {
        function: "printout",
        values: vec![first],
    };
    let router = match output_name(env, &args, 0)? {
        Some(router) => router,
        None => return Err(Unwind::Error),
    };
    for expr in &exprs[1..] {
        let value = env.eval(expr, frame)?;
        if let Some(router) = &router {
            env.write(router, &piece(&value));
        }
    }
    Ok(Value::Void)
}

/// `(print <expr>*)`: like `(printout t ...)`.
fn print(env: &mut Environment, args: &Args) -> Eval {
    let text = output_text(&args.values);
    env.write("stdout", &text);
    Ok(Value::Void)
}

/// `(println <expr>*)`: `print` and a newline.
fn println(env: &mut Environment, args: &Args) -> Eval {
    let mut text = output_text(&args.values);
    text.push('\n');
    env.write("stdout", &text);
    Ok(Value::Void)
}
