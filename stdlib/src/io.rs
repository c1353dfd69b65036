//! Output: `printout`, `print`, `println`.

use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::{Args, Environment, Eval, Registry, Value};

pub fn install(r: &mut Registry) {
    r.strict("printout", Arity::at_least(1), printout);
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

/// `(printout <logical-name> <expr>*)`
fn printout(env: &mut Environment, args: &Args) -> Eval {
    let name = match args.get(0) {
        Value::Symbol(s) | Value::String(s) | Value::InstanceName(s) => s.to_string(),
        Value::Integer(i) => i.to_string(),
        Value::Float(f) => clipsx_lang::number::format_float(*f),
        _ => {
            return Err(env.type_error(args, 0, "symbol, string, instance name, integer, or float"))
        }
    };
    let text = output_text(&args.values[1..]);
    match name.as_str() {
        "nil" => {}
        "t" | "stdout" => env.write("stdout", &text),
        "stderr" | "werror" | "wwarning" | "stdwrn" | "wdisplay" | "wtrace" | "wdialog"
        | "wprompt" => env.write(&name, &text),
        _ => {
            return Err(env.error(
                ErrorId::new("ROUTER", 1),
                format!("Logical name '{name}' was not recognized."),
            ))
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
