//! Positions in open files and other stream control: `unget-char`, `seek`, `tell`, `rewind`,
//! `flush`, and the working directory (`chdir`), with CLIPS 6.4's messages and values.
//!
//! As in CLIPS, a logical name argument of `t` means standard input for `unget-char` and is
//! illegal for the others ([IOFUN1]); a name no router knows is [ROUTER1] (except for
//! `flush`, which answers FALSE); a known name that is not an open file (`stdout`, `stdin`)
//! answers FALSE.

use crate::io::{illegal_name, logical_name, unrecognized, NAME_TYPES};
use clipsx_lang::Arity;
use clipsx_runtime::files::Whence;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Value};

const NAME: Types = Types::NUMBER.or(Types::LEXEME).or(Types::INSTANCE_NAME);

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "unget-char",
        Arity::between(1, 2),
        ArgTypes {
            default: Types::ANY,
            each: &[NAME, Types::INTEGER],
        },
        unget_char,
    )
    .doc("the character code pushed back onto a logical name (stdin by default), to be read next; -1 for -1")
    .returns(Types::INTEGER)
    .on_error(OnError::Zero);
    r.strict_typed(
        "seek",
        Arity::exactly(3),
        ArgTypes {
            default: Types::ANY,
            each: &[NAME, Types::INTEGER, Types::SYMBOL],
        },
        seek,
    )
    .doc("TRUE when the position of an open file moved to an offset from seek-set (the start), seek-cur or seek-end")
    .on_error(OnError::False);
    r.strict_typed("tell", Arity::exactly(1), ArgTypes::all(NAME), tell)
        .doc("the position in an open file (its byte offset), or FALSE")
        .on_error(OnError::False);
    r.strict_typed("rewind", Arity::exactly(1), ArgTypes::all(NAME), rewind)
        .doc("TRUE when an open file was moved back to its start")
        .on_error(OnError::False);
    r.strict_typed("flush", Arity::between(0, 1), ArgTypes::all(NAME), flush)
        .doc("TRUE when the file of the logical name (or, without one, any open file) was flushed")
        .on_error(OnError::False);
    r.strict_typed("chdir", Arity::between(0, 1), ArgTypes::all(Types::LEXEME), chdir)
        .doc("TRUE when the working directory changed to the directory named; without one, whether chdir is supported (TRUE)")
        .on_error(OnError::False);
}

/// The logical name of argument `i` (CLIPS's `GetLogicalName`): `t` stands for `default`
/// (`None`: `t` is illegal here).
fn name_arg(
    env: &mut Environment,
    args: &Args,
    i: usize,
    default: Option<&str>,
) -> Eval<Option<String>> {
    match logical_name(args.get(i)) {
        Some(name) if name == "t" || name == "T" => Ok(default.map(str::to_string)),
        Some(name) => Ok(Some(name)),
        None => Err(env.type_error(args, i, NAME_TYPES)),
    }
}

/// A logical name some router recognizes (an open file, a console name, standard input),
/// else [ROUTER1].
fn known_name(env: &mut Environment, name: String) -> Eval<String> {
    if env.is_output_router(&name) || env.is_input_router(&name) {
        Ok(name)
    } else {
        Err(unrecognized(env, &name))
    }
}

/// The logical name `seek`, `tell` and `rewind` take: not `t`, and known to a router.
fn file_name_arg(env: &mut Environment, args: &Args, function: &str) -> Eval<String> {
    match name_arg(env, args, 0, None)? {
        Some(name) => known_name(env, name),
        None => Err(illegal_name(env, function)),
    }
}

/// `(unget-char [<logical-name>] <code>)`: C's `ungetc` on the router, so the code is
/// pushed back as a byte (`-5` as 251); -1 (C's EOF) pushes nothing.
fn unget_char(env: &mut Environment, args: &Args) -> Eval {
    let name = match args.len() {
        1 => "stdin".to_string(),
        _ => match name_arg(env, args, 0, Some("stdin"))? {
            Some(name) => name,
            // CLIPS names the function so in this message.
            None => {
                let e = illegal_name(env, "ungetc-char");
                return Err(env.fail_with(e, Value::Integer(-1)));
            }
        },
    };
    let name = match known_name(env, name) {
        Ok(name) => name,
        Err(e) => return Err(env.fail_with(e, Value::Integer(-1))),
    };
    let code_at = args.len() - 1;
    let Value::Integer(code) = *args.get(code_at) else {
        return Err(env.type_error(args, code_at, "integer"));
    };
    // C converts the code to an int, then (unless it is EOF) to an unsigned char.
    let code = code as i32;
    if code == -1 || !env.is_input_router(&name) {
        return Ok(Value::Integer(-1));
    }
    let byte = code as u8;
    env.ungetc(&name, byte);
    Ok(Value::Integer(i64::from(byte)))
}

fn seek(env: &mut Environment, args: &Args) -> Eval {
    let name = file_name_arg(env, args, "seek")?;
    let Value::Integer(offset) = *args.get(1) else {
        return Err(env.type_error(args, 1, "integer"));
    };
    let whence = match args.get(2) {
        Value::Symbol(s) => match &**s {
            "seek-set" => Whence::Start,
            "seek-cur" => Whence::Current,
            "seek-end" => Whence::End,
            _ => {
                // CLIPS reports this one without halting: the call answers FALSE and
                // evaluation goes on.
                let _ =
                    env.type_error(args, 2, "symbol with value seek-set, seek-cur, or seek-end");
                return Ok(Value::boolean(false));
            }
        },
        _ => return Err(env.type_error(args, 2, "symbol")),
    };
    Ok(Value::boolean(env.files().seek(&name, offset, whence)))
}

fn tell(env: &mut Environment, args: &Args) -> Eval {
    let name = file_name_arg(env, args, "tell")?;
    Ok(match env.files().tell(&name) {
        Some(Some(position)) => Value::Integer(position),
        _ => Value::boolean(false),
    })
}

fn rewind(env: &mut Environment, args: &Args) -> Eval {
    // CLIPS 6.4's rewind names flush in its [IOFUN1] message.
    let name = file_name_arg(env, args, "flush")?;
    Ok(Value::boolean(env.files().rewind(&name)))
}

/// `(flush [<logical-name>])`: FALSE for a name that is not an open file (even one no
/// router knows: CLIPS does not report it).
fn flush(env: &mut Environment, args: &Args) -> Eval {
    if args.is_empty() {
        return Ok(Value::boolean(env.files().flush_all()));
    }
    match name_arg(env, args, 0, None)? {
        Some(name) => Ok(Value::boolean(env.files().flush(&name))),
        None => Err(illegal_name(env, "flush")),
    }
}

fn chdir(env: &mut Environment, args: &Args) -> Eval {
    if args.is_empty() {
        return Ok(Value::boolean(true));
    }
    let path = match args.get(0) {
        Value::Symbol(s) | Value::String(s) => s.to_string(),
        _ => return Err(env.type_error(args, 0, "symbol or string")),
    };
    Ok(Value::boolean(std::env::set_current_dir(path).is_ok()))
}
