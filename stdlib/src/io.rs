//! Output: `printout`, `print`, `println`.

use clipsx_lang::ast::Expr;
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::router;
use clipsx_runtime::{Args, Environment, Eval, Frame, Registry, Value};

pub fn install(r: &mut Registry) {
    r.lazy("printout", Arity::at_least(1), printout);
    r.strict("print", Arity::ANY, print);
    r.strict("println", Arity::ANY, println);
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

/// `(printout <logical-name> <expr>*)`. Each argument is written as soon as it is evaluated,
/// as CLIPS does, so the text before a failing argument is still printed.
fn printout(env: &mut Environment, frame: &mut Frame, exprs: &[Expr]) -> Eval {
    let first = env.eval(&exprs[0], frame)?;
    let name = match &first {
        Value::Symbol(s) | Value::String(s) | Value::InstanceName(s) => s.to_string(),
        Value::Integer(i) => i.to_string(),
        Value::Float(f) => clipsx_lang::number::format_float(*f),
        _ => {
            let args = Args {
                function: "printout",
                values: vec![first],
            };
            let expected = "integer, float, symbol, string, or instance name";
            return Err(env.type_error(&args, 0, expected));
        }
    };
    let router = match name.as_str() {
        "nil" => None,
        "t" => Some("stdout".to_string()),
        known if router::is_output_name(known) => Some(name),
        _ => {
            return Err(env.error(
                ErrorId::new("ROUTER", 1),
                format!("Logical name '{name}' was not recognized by any routers."),
            ))
        }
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
