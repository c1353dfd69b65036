//! Console commands: `load`, `load*`, `batch`, `batch*`, `exit`.

use crate::args::lexeme;
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{Args, BatchMode, Environment, Eval, Registry, Value};

pub fn install(r: &mut Registry) {
    r.strict("load", Arity::exactly(1), |e, a| load(e, a, true))
        .on_error(OnError::False);
    r.strict("load*", Arity::exactly(1), |e, a| load(e, a, false))
        .on_error(OnError::False);
    r.strict("batch", Arity::exactly(1), |e, a| {
        batch(e, a, BatchMode::Echo)
    })
    .on_error(OnError::False);
    r.strict("batch*", Arity::exactly(1), |e, a| {
        batch(e, a, BatchMode::Silent)
    })
    .on_error(OnError::False);
    r.strict("exit", Arity::between(0, 1), exit);
}

const FILE_NAME: &str = "symbol, string, or instance name";

fn open_error(env: &mut Environment, function: &str, path: &str) -> clipsx_runtime::Unwind {
    env.error(
        ErrorId::new("ARGACCES", 3),
        format!("Function '{function}' was unable to open file '{path}'."),
    )
}

fn load(env: &mut Environment, args: &Args, progress: bool) -> Eval {
    let path = lexeme(env, args, 0, FILE_NAME)?.to_string();
    match env.load_file(&path, progress) {
        Ok(ok) => Ok(Value::boolean(ok)),
        Err(_) => {
            open_error(env, args.function, &path);
            Ok(Value::boolean(false))
        }
    }
}

fn batch(env: &mut Environment, args: &Args, mode: BatchMode) -> Eval {
    let path = lexeme(env, args, 0, FILE_NAME)?.to_string();
    match env.batch_file(&path, mode) {
        Ok(()) => Ok(Value::boolean(true)),
        Err(_) => {
            open_error(env, args.function, &path);
            Ok(Value::boolean(false))
        }
    }
}

fn exit(env: &mut Environment, args: &Args) -> Eval {
    let code = match args.values.first() {
        Some(Value::Integer(i)) => *i as i32,
        Some(_) => return Err(env.type_error(args, 0, "integer")),
        None => 0,
    };
    env.request_exit(code);
    Ok(Value::Void)
}
