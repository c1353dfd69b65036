//! Strings and symbols. Positions and lengths count characters; case changes and comparisons
//! work on bytes, as CLIPS's C library calls do (only ASCII letters change case).

use crate::args::{integer, lexeme};
use crate::error_code;
use clipsx_lang::diagnostic::{Diagnostic, ErrorId};
use clipsx_lang::lexer::{self, TokenKind};
use clipsx_lang::{Arity, Span};
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Value};

const TEXT: Types = Types::LEXEME.or(Types::INSTANCE_NAME);
const TEXT_NAME: &str = "symbol, string, or instance name";

pub fn install(r: &mut Registry) {
    let lexeme = ArgTypes::all(TEXT);
    let field = ArgTypes::all(Types::NUMBER.or(Types::LEXEME).or(Types::INSTANCE_NAME));
    r.strict_typed("str-cat", Arity::at_least(1), field, |e, a| {
        concatenate(e, a).map(|s| Value::string(&s))
    })
    .doc("a string of the arguments' texts joined")
    .on_error(OnError::EmptyString)
    // CLIPS declares str-cat and sym-cat as giving a string or symbol (the read-time type
    // checks of calls go by that).
    .returns(Types::LEXEME);
    r.strict_typed("sym-cat", Arity::at_least(1), field, |e, a| {
        concatenate(e, a).map(|s| Value::symbol(&s))
    })
    .doc("a symbol of the arguments' texts joined")
    .on_error(OnError::Nil)
    .returns(Types::LEXEME);
    r.strict_typed("str-length", Arity::exactly(1), lexeme, str_length)
        .doc("the number of characters of a string or symbol")
        .on_error(OnError::Zero)
        .returns(Types::INTEGER);
    r.strict_typed("upcase", Arity::exactly(1), lexeme, |e, a| {
        case(e, a, str::to_ascii_uppercase)
    })
    .doc("the argument with its letters in upper case, of the same type")
    .on_error(OnError::EmptyString)
    .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
    r.strict_typed("lowcase", Arity::exactly(1), lexeme, |e, a| {
        case(e, a, str::to_ascii_lowercase)
    })
    .doc("the argument with its letters in lower case, of the same type")
    .on_error(OnError::EmptyString)
    .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
    r.strict_typed("str-index", Arity::exactly(2), lexeme, str_index)
        .doc("the position of the first string in the second, or FALSE")
        .on_error(OnError::False);
    r.strict_typed(
        "sub-string",
        Arity::exactly(3),
        ArgTypes {
            default: TEXT,
            each: &[Types::INTEGER, Types::INTEGER],
        },
        sub_string,
    )
    .doc("the characters from a start to an end position of a string, as a string")
    .on_error(OnError::EmptyString)
    .returns(Types::STRING);
    r.strict_typed(
        "str-compare",
        Arity::between(2, 3),
        ArgTypes {
            default: TEXT,
            each: &[TEXT, TEXT, Types::INTEGER],
        },
        str_compare,
    )
    .doc("-1, 0 or 1 as the first string sorts before, with or after the second")
    .on_error(OnError::Zero)
    .returns(Types::INTEGER);
    r.strict_typed("str-replace", Arity::exactly(3), lexeme, str_replace)
        .doc("the first argument with each occurrence of the second replaced by the third")
        .on_error(OnError::EmptyString)
        .returns(Types::LEXEME.or(Types::INSTANCE_NAME));
    r.strict_typed(
        "string-to-field",
        Arity::exactly(1),
        lexeme,
        string_to_field,
    )
    .doc("the first field read from a string (EOF if there is none)")
    .on_error(OnError::False);
}

/// Run-time wording of str-cat and sym-cat (the reader words its check by type order).
const CONCATENABLE: &str = "string, instance name, symbol, float, or integer";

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
    let s = lexeme(env, args, 0, TEXT_NAME)?;
    Ok(Value::Integer(s.chars().count() as i64))
}

/// A text of the same type as `like` (symbol, string or instance name).
fn same_type(like: &Value, text: &str) -> Value {
    match like {
        Value::Symbol(_) => Value::symbol(text),
        Value::InstanceName(_) => Value::InstanceName(text.into()),
        _ => Value::string(text),
    }
}

/// `upcase`/`lowcase` keep the argument's type.
fn case(env: &mut Environment, args: &Args, f: fn(&str) -> String) -> Eval {
    let s = lexeme(env, args, 0, TEXT_NAME)?;
    Ok(same_type(args.get(0), &f(s)))
}

/// The 1-based character position where `needle` first occurs in `haystack`.
pub(crate) fn char_index(needle: &str, haystack: &str) -> Option<usize> {
    haystack
        .find(needle)
        .map(|byte| haystack[..byte].chars().count() + 1)
}

fn str_index(env: &mut Environment, args: &Args) -> Eval {
    let needle = lexeme(env, args, 0, TEXT_NAME)?;
    let haystack = lexeme(env, args, 1, TEXT_NAME)?;
    Ok(match char_index(needle, haystack) {
        Some(i) => Value::Integer(i as i64),
        None => Value::boolean(false),
    })
}

/// Characters `start..=end` (1-based, clamped to the string); empty when the range is.
pub(crate) fn char_range(s: &str, start: i64, end: i64) -> String {
    let first = start.max(1);
    if end < first {
        return String::new();
    }
    let skip = usize::try_from(first - 1).unwrap_or(usize::MAX);
    let take = usize::try_from(end - first + 1).unwrap_or(usize::MAX);
    s.chars().skip(skip).take(take).collect()
}

fn sub_string(env: &mut Environment, args: &Args) -> Eval {
    let start = integer(env, args, 0)?;
    let end = integer(env, args, 1)?;
    let s = lexeme(env, args, 2, TEXT_NAME)?;
    Ok(Value::string(&char_range(s, start, end)))
}

/// C's `strcmp`, or `strncmp` with a length (a negative one is huge, as a `size_t`), as -1, 0
/// or 1.
pub(crate) fn compare_bytes(a: &str, b: &str, limit: Option<i64>) -> i64 {
    let (mut a, mut b) = (a.as_bytes(), b.as_bytes());
    if let Some(n) = limit.and_then(|n| usize::try_from(n).ok()) {
        a = &a[..a.len().min(n)];
        b = &b[..b.len().min(n)];
    }
    match a.cmp(b) {
        std::cmp::Ordering::Less => -1,
        std::cmp::Ordering::Equal => 0,
        std::cmp::Ordering::Greater => 1,
    }
}

fn str_compare(env: &mut Environment, args: &Args) -> Eval {
    let a = lexeme(env, args, 0, TEXT_NAME)?;
    let b = lexeme(env, args, 1, TEXT_NAME)?;
    let limit = if args.len() > 2 {
        Some(integer(env, args, 2)?)
    } else {
        None
    };
    Ok(Value::Integer(compare_bytes(a, b, limit)))
}

fn str_replace(env: &mut Environment, args: &Args) -> Eval {
    let s = lexeme(env, args, 0, TEXT_NAME)?;
    let find = lexeme(env, args, 1, TEXT_NAME)?;
    let with = lexeme(env, args, 2, TEXT_NAME)?;
    let replaced = if find.is_empty() {
        s.to_string()
    } else {
        s.replace(find, with)
    };
    Ok(same_type(args.get(0), &replaced))
}

/// What the reader's scanner makes of the start of `text`: the field it reads, or `EOF`.
/// Tokens that are not constants (parentheses, variables, `~`) become symbols of their text.
/// The diagnostic is CLIPS's report on the way (an overflowing integer, an open string).
pub(crate) fn first_field(text: &str) -> (Value, Option<Diagnostic>) {
    let tokens = lexer::tokenize(text);
    let tok = tokens[0];
    let span = tok.span;
    let slice = &text[span.start as usize..span.end as usize];
    match tok.kind {
        TokenKind::Eof => (Value::symbol("EOF"), None),
        TokenKind::Integer => {
            let (v, overflowed) = lexer::parse_integer(slice);
            let warning = overflowed.then(|| {
                Diagnostic::warning(
                    Some(ErrorId::SCANNER1),
                    "Over or underflow of long long integer.",
                    span,
                )
            });
            (Value::Integer(v), warning)
        }
        TokenKind::Float => (Value::Float(lexer::parse_float(slice)), None),
        TokenKind::String => (Value::string(&lexer::unescape_string(slice)), None),
        TokenKind::UnterminatedString => (
            Value::string(&lexer::unescape_string(slice)),
            Some(Diagnostic::error(
                Some(ErrorId::SCANNER1),
                "Encountered End-Of-File while scanning a string",
                Span::default(),
            )),
        ),
        TokenKind::InstanceName => (Value::InstanceName(slice[1..slice.len() - 1].into()), None),
        _ => (Value::symbol(slice), None),
    }
}

/// `(string-to-field <text>)`, which also sets the error code (`get-error`): FALSE, `EOF`
/// for a string with no field, `INVALID_ARGUMENT` for an argument of another type.
fn string_to_field(env: &mut Environment, args: &Args) -> Eval {
    error_code::clear(env);
    let text = match lexeme(env, args, 0, TEXT_NAME) {
        Ok(text) => text,
        Err(e) => {
            error_code::set_symbol(env, "INVALID_ARGUMENT");
            return Err(e);
        }
    };
    let (value, report) = first_field(text);
    if let Some(diag) = report {
        env.report(&diag);
    }
    if text_has_no_field(text) {
        error_code::set_symbol(env, "EOF");
    }
    Ok(value)
}

/// True when the first token of `text` is the end of the text.
fn text_has_no_field(text: &str) -> bool {
    lexer::tokenize(text)[0].kind == TokenKind::Eof
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_count_characters() {
        assert_eq!(char_index("b", "aéb"), Some(3));
        assert_eq!(char_index("", "abc"), Some(1));
        assert_eq!(char_index("x", "abc"), None);
        assert_eq!(char_range("aébc", 2, 3), "éb");
        assert_eq!(char_range("hello", 0, 2), "he");
        assert_eq!(char_range("hello", 4, 99), "lo");
        assert_eq!(char_range("hello", 3, 2), "");
        assert_eq!(char_range("hello", i64::MIN, i64::MAX), "hello");
    }

    #[test]
    fn comparisons_are_signs() {
        assert_eq!(compare_bytes("apple", "banana", None), -1);
        assert_eq!(compare_bytes("abcd", "abzz", Some(2)), 0);
        assert_eq!(compare_bytes("abc", "abd", Some(-1)), -1);
        assert_eq!(compare_bytes("abc", "ab", None), 1);
    }

    #[test]
    fn first_fields() {
        assert_eq!(first_field("  42 x").0, Value::Integer(42));
        assert_eq!(first_field("1e5").0, Value::Float(100000.0));
        assert_eq!(first_field("").0, Value::symbol("EOF"));
        assert_eq!(first_field("; note").0, Value::symbol("EOF"));
        assert_eq!(first_field("(a b)").0, Value::symbol("("));
        assert_eq!(first_field("?x").0, Value::symbol("?x"));
        assert_eq!(first_field("[i]").0, Value::InstanceName("i".into()));
        assert_eq!(first_field("\"a\\\"b\"").0, Value::string("a\"b"));
        let (v, diag) = first_field("\"open");
        assert_eq!(v, Value::string("open"));
        assert!(diag.is_some());
        assert!(first_field("99999999999999999999").1.is_some());
    }
}
