//! The procedural special forms. Their syntax is read by `clipsx-lang` and their evaluation
//! is the evaluator's; registering them here makes them known names with CLIPS's arities.
//! `funcall` calls a function chosen at run time.

use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Value};

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "funcall",
        Arity::at_least(1),
        ArgTypes {
            default: Types::ANY,
            each: &[Types::LEXEME],
        },
        funcall,
    )
    .doc("calls the function named by the first argument with the other arguments")
    .on_error(OnError::False);
    for name in [
        "if",
        "while",
        "loop-for-count",
        "switch",
        "progn",
        "progn$",
        "foreach",
        "bind",
        "return",
        "break",
        "any-factp",
        "find-fact",
        "find-all-facts",
        "do-for-fact",
        "do-for-all-facts",
        "delayed-do-for-all-facts",
    ] {
        // A failing progn answers FALSE (the others are read as forms of their own).
        let on_error = match name {
            "progn" => OnError::False,
            _ => OnError::Nothing,
        };
        r.special_form(name).on_error(on_error);
    }
}

/// `(funcall <name> <arg>*)`; an unknown name is reported and gives FALSE, as in CLIPS.
fn funcall(env: &mut Environment, args: &Args) -> Eval {
    let name = args.get(0).lexeme().unwrap_or("").to_string();
    match env.call_by_name(&name, args.values[1..].to_vec()) {
        Some(Ok(v)) => Ok(v),
        Some(Err(_)) => Ok(Value::boolean(false)),
        None => {
            let expected = "function, deffunction, or generic function name";
            env.type_error(args, 0, expected);
            Ok(Value::boolean(false))
        }
    }
}
