//! `(format <logical-name> <control-string> <value>*)`: C-style formatted text, written to
//! the logical name (none for `nil`) and returned as a string.
//!
//! The control string is read as CLIPS 6.4 reads it: `%n` `%r` `%t` `%v` `%%` stand for
//! newline, carriage return, tab, vertical tab and `%`; any other directive is `%`, flags
//! (`-` `+` space `#` `0`), a width, an optional `.precision` and one of `d o x u c s e f g`.
//! Anything else is an invalid flag (`[IOFUN3]`), reported before anything is printed, as is
//! a wrong number of values. Numbers are printed exactly as C's `printf` prints them.

use crate::io::output_name;
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::function::OnError;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Registry, Types, Value};

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "format",
        Arity::at_least(2),
        ArgTypes {
            default: Types::ANY,
            each: &[Types::ANY, Types::STRING],
        },
        format,
    )
    .doc("the formatted string (also written to the logical name unless it is nil)")
    .on_error(OnError::EmptyString)
    .returns(Types::STRING);
}

/// One piece of a control string.
#[derive(Clone, Debug, PartialEq)]
pub enum Piece {
    Text(String),
    Directive(Spec),
}

/// A directive that takes a value: `%-08.3f` is `minus`, `zero`, width 8, precision 3, `f`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Spec {
    pub minus: bool,
    pub plus: bool,
    pub space: bool,
    pub hash: bool,
    pub zero: bool,
    pub width: usize,
    pub precision: Option<usize>,
    pub conversion: char,
}

/// The pieces of a control string, or the text of its first invalid directive.
pub fn parse(control: &str) -> Result<Vec<Piece>, String> {
    let mut pieces = Vec::new();
    let mut text = String::new();
    let mut chars = control.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '%' {
            text.push(c);
            continue;
        }
        let literal = match chars.peek() {
            Some('n') => Some('\n'),
            Some('r') => Some('\r'),
            Some('t') => Some('\t'),
            Some('v') => Some('\x0b'),
            Some('%') => Some('%'),
            _ => None,
        };
        if let Some(l) = literal {
            chars.next();
            text.push(l);
            continue;
        }
        let mut seen = String::from("%");
        let mut spec = Spec::default();
        let mut digits = String::new();
        let mut in_precision = false;
        loop {
            let Some(c) = chars.next() else {
                return Err(seen);
            };
            seen.push(c);
            match c {
                'd' | 'o' | 'x' | 'u' | 'c' | 's' | 'e' | 'f' | 'g' => {
                    spec.conversion = c;
                    break;
                }
                '0'..='9' => {
                    if c == '0' && digits.is_empty() && !in_precision {
                        spec.zero = true;
                    } else {
                        digits.push(c);
                    }
                }
                '.' if !in_precision => {
                    spec.width = number(&digits);
                    digits.clear();
                    in_precision = true;
                }
                '-' if !in_precision && digits.is_empty() => spec.minus = true,
                '+' if !in_precision && digits.is_empty() => spec.plus = true,
                ' ' if !in_precision && digits.is_empty() => spec.space = true,
                '#' if !in_precision && digits.is_empty() => spec.hash = true,
                _ => return Err(seen),
            }
        }
        if in_precision {
            spec.precision = Some(number(&digits));
        } else {
            spec.width = number(&digits);
        }
        if !text.is_empty() {
            pieces.push(Piece::Text(std::mem::take(&mut text)));
        }
        pieces.push(Piece::Directive(spec));
    }
    if !text.is_empty() {
        pieces.push(Piece::Text(text));
    }
    Ok(pieces)
}

/// A width or precision; absurd ones are capped so that a control string cannot make
/// formatting allocate without bound.
fn number(digits: &str) -> usize {
    const MAX: usize = 4096;
    if digits.is_empty() {
        return 0;
    }
    digits.parse::<usize>().map_or(MAX, |n| n.min(MAX))
}

fn format(env: &mut Environment, args: &Args) -> Eval {
    let empty = Value::string("");
    let Some(name) = output_name(env, args, 0)? else {
        return Ok(empty);
    };
    let Value::String(control) = args.get(1) else {
        return Err(env.type_error(args, 1, "string"));
    };
    let pieces = match parse(control) {
        Ok(p) => p,
        Err(flag) => {
            let message = format!("Invalid format flag \"{flag}\" specified in format function.");
            return Err(env.error(ErrorId::new("IOFUN", 3), message));
        }
    };
    let wanted = pieces
        .iter()
        .filter(|p| matches!(p, Piece::Directive(_)))
        .count();
    if wanted + 2 != args.len() {
        let n = wanted + 2;
        let plural = if n == 1 { "" } else { "s" };
        let message = format!("Function 'format' expected exactly {n} argument{plural}.");
        return Err(env.error(ErrorId::new("ARGACCES", 1), message));
    }
    let mut out = String::new();
    let mut next = 2;
    for piece in &pieces {
        match piece {
            Piece::Text(t) => out.push_str(t),
            Piece::Directive(spec) => {
                let text = match render(spec, args.get(next)) {
                    Ok(text) => text,
                    Err(expected) => return Err(env.type_error(args, next, expected)),
                };
                out.push_str(&text);
                next += 1;
            }
        }
    }
    if let Some(name) = name {
        env.write(&name, &out);
    }
    Ok(Value::string(&out))
}

/// One directive applied to its value, or the types it wanted.
pub fn render(spec: &Spec, value: &Value) -> Result<String, &'static str> {
    const NUMBER: &str = "integer or float";
    let text = match spec.conversion {
        's' => match value {
            Value::Symbol(s) | Value::String(s) => pad(spec, truncate(s, spec.precision), false),
            _ => return Err("symbol or string"),
        },
        'c' => {
            let c = match value {
                Value::Symbol(s) | Value::String(s) => s.chars().next().unwrap_or('\0'),
                Value::Integer(i) => char::from(*i as u8),
                _ => return Err("symbol, string, or integer"),
            };
            // C's string ends at a NUL character.
            let mut text = pad(spec, &c.to_string(), false);
            if let Some(end) = text.find('\0') {
                text.truncate(end);
            }
            text
        }
        'd' | 'o' | 'x' | 'u' => {
            let i = match value {
                Value::Integer(i) => *i,
                Value::Float(f) => c_truncate(*f),
                _ => return Err(NUMBER),
            };
            integer(spec, i)
        }
        _ => {
            let x = match value {
                Value::Integer(i) => *i as f64,
                Value::Float(f) => *f,
                _ => return Err(NUMBER),
            };
            float(spec, x)
        }
    };
    Ok(text)
}

/// C's `(long long)` of a double on x86-64: out of range (and NaN) gives the minimum.
fn c_truncate(f: f64) -> i64 {
    if f.is_nan() || f >= 9.223372036854775807e18 || f < -9.223372036854775808e18 {
        i64::MIN
    } else {
        f as i64
    }
}

/// At most `precision` bytes of `s` (never splitting a character).
fn truncate(s: &str, precision: Option<usize>) -> &str {
    match precision {
        Some(p) if p < s.len() => {
            let mut end = p;
            while !s.is_char_boundary(end) {
                end -= 1;
            }
            &s[..end]
        }
        _ => s,
    }
}

/// `body` padded to the width: on the right with `-`, else on the left with spaces, or with
/// zeros after the sign and `0x` prefix when `zeros`.
fn pad(spec: &Spec, body: &str, zeros: bool) -> String {
    let len = body.chars().count();
    if len >= spec.width {
        return body.to_string();
    }
    let fill = spec.width - len;
    if spec.minus {
        format!("{body}{}", " ".repeat(fill))
    } else if zeros {
        let prefix_len = if body.starts_with("0x") {
            2
        } else {
            usize::from(body.starts_with(['-', '+', ' ']))
        };
        let (prefix, digits) = body.split_at(prefix_len);
        format!("{prefix}{}{digits}", "0".repeat(fill))
    } else {
        format!("{}{body}", " ".repeat(fill))
    }
}

fn sign(spec: &Spec, negative: bool) -> &'static str {
    if negative {
        "-"
    } else if spec.plus {
        "+"
    } else if spec.space {
        " "
    } else {
        ""
    }
}

fn integer(spec: &Spec, i: i64) -> String {
    let (negative, mut digits) = match spec.conversion {
        'd' => (i < 0, i.unsigned_abs().to_string()),
        'u' => (false, (i as u64).to_string()),
        'x' => (false, format!("{:x}", i as u64)),
        _ => (false, format!("{:o}", i as u64)),
    };
    if let Some(p) = spec.precision {
        if p == 0 && i == 0 {
            digits.clear();
        }
        if digits.len() < p {
            digits = format!("{}{digits}", "0".repeat(p - digits.len()));
        }
    }
    let prefix = match spec.conversion {
        'x' if spec.hash && i != 0 => "0x",
        'o' if spec.hash && !digits.starts_with('0') => "0",
        'd' => sign(spec, negative),
        _ => "",
    };
    let body = format!("{prefix}{digits}");
    pad(
        spec,
        &body,
        spec.zero && spec.precision.is_none() && !spec.minus,
    )
}

fn float(spec: &Spec, x: f64) -> String {
    let negative = x.is_sign_negative() && !x.is_nan();
    let a = x.abs();
    let digits = if !a.is_finite() {
        if a.is_nan() { "nan" } else { "inf" }.to_string()
    } else {
        let p = spec.precision.unwrap_or(6);
        match spec.conversion {
            'f' => fixed(a, p, spec.hash),
            'e' => exponential(a, p, spec.hash),
            _ => general(a, p, spec.hash),
        }
    };
    let body = format!("{}{digits}", sign(spec, negative));
    pad(spec, &body, spec.zero && !spec.minus && a.is_finite())
}

fn fixed(a: f64, p: usize, hash: bool) -> String {
    let mut s = format!("{a:.p$}");
    if hash && p == 0 {
        s.push('.');
    }
    s
}

/// C's `%.{p}e` of a non-negative finite number: `3.14e+04`.
fn exponential(a: f64, p: usize, hash: bool) -> String {
    let s = format!("{a:.p$e}");
    let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let dot = if hash && p == 0 { "." } else { "" };
    let sign = if exponent < 0 { '-' } else { '+' };
    format!("{mantissa}{dot}e{sign}{:02}", exponent.abs())
}

/// C's `%.{p}g`: `%e` or `%f` by the exponent, trailing zeros removed unless `#`.
fn general(a: f64, p: usize, hash: bool) -> String {
    let p = p.max(1);
    let exponent = if a == 0.0 {
        0
    } else {
        let s = format!("{a:.*e}", p - 1);
        s.split_once('e')
            .and_then(|(_, e)| e.parse::<i32>().ok())
            .unwrap_or(0)
    };
    let s = if exponent < -4 || exponent >= p as i32 {
        exponential(a, p - 1, hash)
    } else {
        fixed(a, (p as i32 - 1 - exponent) as usize, hash)
    };
    if hash {
        return s;
    }
    match s.split_once('e') {
        Some((m, e)) => format!("{}e{e}", strip_zeros(m)),
        None => strip_zeros(&s).to_string(),
    }
}

fn strip_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(control: &str, value: Value) -> String {
        match parse(control).expect("valid").as_slice() {
            [Piece::Directive(spec)] => render(spec, &value).expect("renders"),
            other => panic!("not one directive: {other:?}"),
        }
    }

    #[test]
    fn literal_directives_and_text() {
        assert_eq!(
            parse("a%nb%rc%%d%t%v").unwrap(),
            vec![Piece::Text("a\nb\rc%d\t\x0b".into())]
        );
    }

    #[test]
    fn invalid_flags_are_reported_as_far_as_read() {
        assert_eq!(parse("%"), Err("%".into()));
        assert_eq!(parse("100%"), Err("%".into()));
        assert_eq!(parse("%5%"), Err("%5%".into()));
        assert_eq!(parse("%ld"), Err("%l".into()));
        assert_eq!(parse("%1.1.1f"), Err("%1.1.".into()));
        assert_eq!(parse("%X"), Err("%X".into()));
        assert_eq!(parse("%3"), Err("%3".into()));
    }

    #[test]
    fn a_directive_is_parsed_into_its_parts() {
        let pieces = parse("x%-08.3fy").unwrap();
        assert_eq!(
            pieces[1],
            Piece::Directive(Spec {
                minus: true,
                zero: true,
                width: 8,
                precision: Some(3),
                conversion: 'f',
                ..Spec::default()
            })
        );
    }

    #[test]
    fn integers_print_as_printf_does() {
        assert_eq!(one("%05d", Value::Integer(42)), "00042");
        assert_eq!(one("%-5d", Value::Integer(42)), "42   ");
        assert_eq!(one("%+08d", Value::Integer(42)), "+0000042");
        assert_eq!(one("% 05d", Value::Integer(42)), " 0042");
        assert_eq!(one("%8.3d", Value::Integer(5)), "     005");
        assert_eq!(one("%d", Value::Float(-3.7)), "-3");
        assert_eq!(one("%d", Value::Float(1e25)), "-9223372036854775808");
        assert_eq!(one("%x", Value::Integer(-1)), "ffffffffffffffff");
        assert_eq!(one("%#x", Value::Integer(255)), "0xff");
        assert_eq!(one("%#o", Value::Integer(8)), "010");
        assert_eq!(one("%.0x", Value::Integer(0)), "");
    }

    #[test]
    fn floats_print_as_printf_does() {
        assert_eq!(one("%f", Value::Integer(2)), "2.000000");
        assert_eq!(one("%08.3f", Value::Float(-3.14159)), "-003.142");
        assert_eq!(one("%e", Value::Float(31415.9)), "3.141590e+04");
        assert_eq!(one("%.0e", Value::Float(2.5)), "2e+00");
        assert_eq!(one("%g", Value::Float(0.0001)), "0.0001");
        assert_eq!(one("%g", Value::Float(1e6)), "1e+06");
        assert_eq!(one("%g", Value::Float(0.0001234567)), "0.000123457");
        assert_eq!(one("%.0g", Value::Float(15.0)), "2e+01");
        assert_eq!(one("%#g", Value::Float(0.5)), "0.500000");
        assert_eq!(one("%g", Value::Float(-0.0)), "-0");
        assert_eq!(one("%.0f", Value::Float(2.5)), "2");
        assert_eq!(one("%#.0f", Value::Float(2.0)), "2.");
    }

    #[test]
    fn huge_widths_are_capped() {
        assert_eq!(one("%99999999999999999999d", Value::Integer(1)).len(), 4096);
        assert_eq!(one("%.f", Value::Float(1.5)), "2");
    }

    #[test]
    fn strings_and_characters() {
        assert_eq!(one("%5.2s", Value::symbol("abcdef")), "   ab");
        assert_eq!(one("%-5c", Value::Integer(67)), "C    ");
        assert_eq!(one("%c", Value::string("xyz")), "x");
        assert_eq!(one("%c", Value::Integer(256)), "");
        assert_eq!(
            render(&parse("%s").unwrap()[0].spec(), &Value::Integer(1)),
            Err("symbol or string")
        );
    }

    impl Piece {
        fn spec(&self) -> Spec {
            match self {
                Piece::Directive(s) => s.clone(),
                Piece::Text(_) => panic!("text"),
            }
        }
    }
}
