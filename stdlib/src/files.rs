//! Files and input: `open`, `close`, `read`, `readline`, `read-number`, `get-char`,
//! `put-char`, `remove`, `rename`, `dribble-on`, `dribble-off`.
//!
//! An opened file is a logical name of its own (`printout`, `format` and the readers take
//! it); `t` and `stdin` read the process's standard input.

use crate::error_code;
use crate::io::{illegal_name, logical_name, output_name, unrecognized, NAME_TYPES};
use crate::multifield::{read_fields, report_open_string};
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::files::valid_mode;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Value};

const NAME: Types = Types::NUMBER.or(Types::LEXEME).or(Types::INSTANCE_NAME);

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "open",
        Arity::between(2, 3),
        ArgTypes {
            default: Types::ANY,
            each: &[Types::LEXEME, NAME, Types::STRING],
        },
        open,
    )
    .doc("TRUE when the file was opened under the logical name (mode \"r\" unless given)")
    .on_error(OnError::False);
    r.strict_typed("close", Arity::between(0, 1), ArgTypes::all(NAME), close)
        .doc("TRUE when the file of the logical name (or, without one, any file) was closed")
        .on_error(OnError::False);
    r.strict_typed("read", Arity::between(0, 1), ArgTypes::all(NAME), |e, a| {
        read_with(e, a, Reader::Field)
    })
    .doc("the next field read from a logical name (stdin by default), or EOF")
    .on_error(OnError::False);
    r.strict_typed(
        "readline",
        Arity::between(0, 1),
        ArgTypes::all(NAME),
        |e, a| read_with(e, a, Reader::Line),
    )
    .doc("the next line read from a logical name as a string, or EOF")
    .on_error(OnError::False);
    r.strict_typed(
        "read-number",
        Arity::between(0, 1),
        ArgTypes::all(NAME),
        |e, a| read_with(e, a, Reader::Number),
    )
    .doc("the next number read from a logical name, FALSE for another field, or EOF")
    .on_error(OnError::False);
    r.strict_typed(
        "get-char",
        Arity::between(0, 1),
        ArgTypes::all(NAME),
        |e, a| read_with(e, a, Reader::Char),
    )
    .doc("the next character code read from a logical name, or -1 at end of file");
    r.strict_typed("put-char", Arity::between(1, 2), ArgTypes::ANY, put_char)
        .doc("nothing; writes the character of a code to a logical name (stdout by default)")
        .returns(Types::VOID);
    r.strict_typed(
        "remove",
        Arity::exactly(1),
        ArgTypes::all(Types::LEXEME),
        remove,
    )
    .doc("TRUE when the file was deleted")
    .on_error(OnError::False);
    r.strict_typed(
        "rename",
        Arity::exactly(2),
        ArgTypes::all(Types::LEXEME),
        rename,
    )
    .doc("TRUE when the file was renamed")
    .on_error(OnError::False);
    r.strict_typed(
        "dribble-on",
        Arity::exactly(1),
        ArgTypes::all(Types::LEXEME),
        dribble_on,
    )
    .doc("TRUE when console output is now also copied to the file")
    .on_error(OnError::False);
    r.strict("dribble-off", Arity::exactly(0), |e, _| {
        e.files().dribble_off();
        Ok(Value::boolean(true))
    })
    .doc("TRUE; console output is no longer copied to a dribble file");
}

fn file_name<'a>(env: &mut Environment, args: &'a Args, i: usize) -> Eval<&'a str> {
    match args.get(i) {
        Value::Symbol(s) | Value::String(s) => Ok(s),
        _ => Err(env.type_error(args, i, "symbol or string")),
    }
}

fn name_of(env: &mut Environment, args: &Args, i: usize) -> Eval<String> {
    match logical_name(args.get(i)) {
        Some(name) => Ok(name),
        None => Err(env.type_error(args, i, NAME_TYPES)),
    }
}

/// `(open <file> <logical-name> [<mode>])`: FALSE (silently) when the file cannot be opened.
fn open(env: &mut Environment, args: &Args) -> Eval {
    let path = file_name(env, args, 0)?.to_string();
    let name = name_of(env, args, 1)?;
    // `t` stands for no name here; the standard streams' names and open files' are in use.
    if name == "t" {
        return Err(illegal_name(env, "open"));
    }
    if matches!(name.as_str(), "stdout" | "stdin" | "stderr" | "stdwrn")
        || env.files().is_open(&name)
    {
        return Err(env.error(
            ErrorId::new("IOFUN", 2),
            format!("Logical name '{name}' already in use."),
        ));
    }
    let mode = match args.values.get(2) {
        None => "r",
        Some(Value::String(m)) if valid_mode(m) => m,
        Some(Value::String(_)) => {
            return Err(env.type_error(args, 2, "'file access mode string'"));
        }
        Some(_) => return Err(env.type_error(args, 2, "string")),
    };
    Ok(Value::boolean(env.files().open(&name, &path, mode)))
}

fn close(env: &mut Environment, args: &Args) -> Eval {
    if args.is_empty() {
        return Ok(Value::boolean(env.files().close_all()));
    }
    let name = name_of(env, args, 0)?;
    if name == "t" {
        return Err(illegal_name(env, "close"));
    }
    Ok(Value::boolean(env.files().close(&name)))
}

#[derive(Clone, Copy)]
enum Reader {
    Field,
    Line,
    Number,
    Char,
}

/// The input logical name of a reader's optional argument (`stdin` when there is none).
fn input_name(env: &mut Environment, args: &Args) -> Eval<String> {
    let name = match args.values.first() {
        None => return Ok("stdin".to_string()),
        Some(_) => name_of(env, args, 0)?,
    };
    if !env.is_input_router(&name) {
        return Err(unrecognized(env, &name));
    }
    Ok(name)
}

fn read_with(env: &mut Environment, args: &Args, reader: Reader) -> Eval {
    if let Reader::Field = reader {
        // `read` clears the error code first, and records why it fails (get-error).
        error_code::clear(env);
    }
    let name = match input_name(env, args) {
        Ok(name) => name,
        Err(e) => {
            if let Reader::Field = reader {
                error_code::set_symbol(env, "LOGICAL_NAME_ERROR");
            }
            return Err(e);
        }
    };
    let value = match reader {
        Reader::Char => match env.getc(&name).flatten() {
            Some(c) => Value::Integer(i64::from(c)),
            None => Value::Integer(-1),
        },
        Reader::Line => match read_line(env, &name) {
            Some(line) => Value::string(&line),
            None => Value::symbol("EOF"),
        },
        Reader::Field => {
            let field = match clipsx_runtime::files::is_stdin(&name) {
                true => read_stdin_field(env, &name),
                false => read_field(env, &name).map(|(v, _)| v),
            };
            field.unwrap_or_else(|| {
                error_code::set_symbol(env, "EOF");
                Value::symbol("EOF")
            })
        }
        // A field the end of the file cuts off reads as EOF, as in CLIPS. (CLIPS 6.4 also
        // returns FALSE for every read-number after its first number; we do not.)
        Reader::Number => match read_field(env, &name) {
            None | Some((_, true)) => Value::symbol("EOF"),
            Some((v @ (Value::Integer(_) | Value::Float(_)), _)) => v,
            _ => {
                error_code::set_symbol(env, "READ_ERROR");
                Value::boolean(false)
            }
        },
    };
    Ok(value)
}

/// The rest of the current line (without its end), or `None` at end of file.
fn read_line(env: &mut Environment, name: &str) -> Option<String> {
    let mut bytes = Vec::new();
    let mut c = env.getc(name).flatten()?;
    loop {
        if c == b'\n' || c == b'\r' {
            break;
        }
        bytes.push(c);
        match env.getc(name).flatten() {
            Some(next) => c = next,
            None => break,
        }
    }
    Some(String::from_utf8_lossy(&bytes).into_owned())
}

/// `read` from standard input, as CLIPS reads it: a whole line is read and its first field
/// kept (the rest of the line is dropped); blank lines are skipped; `None` at the end.
fn read_stdin_field(env: &mut Environment, name: &str) -> Option<Value> {
    loop {
        let line = read_line(env, name)?;
        let (fields, open_string) = read_fields(&line);
        if open_string {
            report_open_string(env);
        }
        if let Some(first) = fields.into_iter().next() {
            return Some(first);
        }
    }
}

/// True for the characters that end a symbol or number in CLIPS's scanner.
fn delimiter(c: u8) -> bool {
    c.is_ascii_whitespace() || matches!(c, b'(' | b')' | b'"' | b';' | b'&' | b'|' | b'~')
}

/// The next field of the input, read as CLIPS's scanner reads it (comments and white space
/// skipped; parentheses and other punctuation read as symbols), and whether the end of the
/// input ended the field; `None` at the end of the input.
fn read_field(env: &mut Environment, name: &str) -> Option<(Value, bool)> {
    // White space and comments before the field.
    let first = loop {
        match env.getc(name).flatten() {
            None => return None,
            Some(b';') => loop {
                match env.getc(name).flatten() {
                    None => return None,
                    Some(b'\n' | b'\r') => break,
                    Some(_) => {}
                }
            },
            Some(c) if c.is_ascii_whitespace() => {}
            Some(c) => break c,
        }
    };
    let mut text = vec![first];
    let mut at_end = false;
    if first == b'"' {
        let mut escaped = false;
        loop {
            match env.getc(name).flatten() {
                None => {
                    at_end = true;
                    break;
                }
                Some(c) => {
                    text.push(c);
                    if escaped {
                        escaped = false;
                    } else if c == b'\\' {
                        escaped = true;
                    } else if c == b'"' {
                        break;
                    }
                }
            }
        }
    } else if !matches!(first, b'(' | b')' | b'&' | b'|' | b'~') {
        loop {
            match env.getc(name).flatten() {
                None => {
                    at_end = true;
                    break;
                }
                Some(c) if delimiter(c) || c == b'<' => {
                    env.ungetc(name, c);
                    break;
                }
                Some(c) => text.push(c),
            }
        }
    }
    let text = String::from_utf8_lossy(&text).into_owned();
    let (fields, open_string) = read_fields(&text);
    if open_string {
        report_open_string(env);
    }
    let value = match fields.into_iter().next() {
        Some(v) => v,
        None => Value::symbol(&text),
    };
    Some((value, at_end))
}

/// `(put-char [<logical-name>] <code>)`.
fn put_char(env: &mut Environment, args: &Args) -> Eval {
    let (router, code_at) = if args.len() == 1 {
        (Some("stdout".to_string()), 0)
    } else {
        match output_name(env, args, 0)? {
            Some(router) => (router, 1),
            None => return Err(clipsx_runtime::Unwind::Error),
        }
    };
    let Value::Integer(code) = args.get(code_at) else {
        return Err(env.type_error(args, code_at, "integer"));
    };
    if let Some(router) = router {
        // C's putc writes one byte.
        let byte = *code as u8;
        let text = String::from_utf8_lossy(&[byte]).into_owned();
        env.write(&router, &text);
    }
    Ok(Value::Void)
}

fn remove(env: &mut Environment, args: &Args) -> Eval {
    let path = file_name(env, args, 0)?;
    let removed = std::fs::remove_file(path).is_ok() || std::fs::remove_dir(path).is_ok();
    Ok(Value::boolean(removed))
}

fn rename(env: &mut Environment, args: &Args) -> Eval {
    let from = file_name(env, args, 0)?;
    let to = file_name(env, args, 1)?;
    Ok(Value::boolean(std::fs::rename(from, to).is_ok()))
}

fn dribble_on(env: &mut Environment, args: &Args) -> Eval {
    let path = file_name(env, args, 0)?.to_string();
    if env.files().dribble_on(&path) {
        return Ok(Value::boolean(true));
    }
    env.error(
        ErrorId::new("ARGACCES", 3),
        format!("Function 'dribble-on' was unable to open file '{path}'."),
    );
    Ok(Value::boolean(false))
}

#[cfg(test)]
mod tests {
    use clipsx_runtime::router::SharedCapture;
    use clipsx_runtime::Value;

    fn temp(name: &str) -> String {
        let dir = std::env::temp_dir();
        let path = dir.join(format!("clipsx-files-{}-{name}", std::process::id()));
        path.to_string_lossy().into_owned()
    }

    fn env() -> (clipsx_runtime::Environment, SharedCapture) {
        let mut env = crate::environment();
        let out = SharedCapture::default();
        env.set_output(Box::new(out.clone()));
        (env, out)
    }

    #[test]
    fn the_dribble_file_gets_console_output_and_errors_but_not_file_output() {
        let (mut env, out) = env();
        let dribble = temp("dribble");
        let data = temp("data");
        let on = format!("(dribble-on \"{dribble}\")");
        assert_eq!(env.eval_str(&on), Some(Value::boolean(true)));
        env.eval_str("(printout t \"seen\" crlf)");
        env.eval_str(&format!("(open \"{data}\" f \"w\")"));
        env.eval_str("(printout f \"in the file only\" crlf)");
        env.eval_str("(close f)");
        env.eval_str("(nth$ 1 1)");
        assert_eq!(env.eval_str("(dribble-off)"), Some(Value::boolean(true)));
        env.eval_str("(printout t \"after\" crlf)");
        let text = std::fs::read_to_string(&dribble).unwrap_or_default();
        let _ = std::fs::remove_file(&dribble);
        let _ = std::fs::remove_file(&data);
        assert!(text.starts_with("seen\n"), "{text:?}");
        assert!(text.contains("[ARGACCES2]"), "{text:?}");
        assert!(!text.contains("in the file only") && !text.contains("after"));
        assert!(out.take().contains("after"));
    }

    #[test]
    fn a_file_opened_for_update_reads_what_was_written() {
        let (mut env, _) = env();
        let path = temp("update");
        env.eval_str(&format!("(open \"{path}\" f \"w+\")"));
        env.eval_str("(printout f \"x\")");
        env.eval_str("(close f)");
        env.eval_str(&format!("(open \"{path}\" f \"r+\")"));
        assert_eq!(env.eval_str("(read f)"), Some(Value::symbol("x")));
        assert_eq!(env.eval_str("(read f)"), Some(Value::symbol("EOF")));
        env.eval_str("(close)");
        let _ = std::fs::remove_file(&path);
    }

    #[test]
    fn read_number_reads_a_number_false_or_eof() {
        let (mut env, _) = env();
        let path = temp("numbers");
        let _ = std::fs::write(&path, "1.5 x 7\n3");
        env.eval_str(&format!("(open \"{path}\" n)"));
        assert_eq!(env.eval_str("(read-number n)"), Some(Value::Float(1.5)));
        assert_eq!(env.eval_str("(read-number n)"), Some(Value::boolean(false)));
        // A field that is no number sets the error code, which read-number never clears.
        assert_eq!(
            env.eval_str("(get-error)"),
            Some(Value::symbol("READ_ERROR"))
        );
        assert_eq!(env.eval_str("(read-number n)"), Some(Value::Integer(7)));
        assert_eq!(
            env.eval_str("(get-error)"),
            Some(Value::symbol("READ_ERROR"))
        );
        // A field cut off by the end of the file is EOF, as in CLIPS.
        assert_eq!(env.eval_str("(read-number n)"), Some(Value::symbol("EOF")));
        env.eval_str("(close n)");
        let _ = std::fs::remove_file(&path);
    }
}
