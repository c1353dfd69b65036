//! The reader's first stage: CLIPS text to tokens.
//!
//! Token boundaries follow the CLIPS 6.4 scanner exactly: a symbol runs until one of the
//! delimiters `< " ( ) & | ~ ; space` or a non-printable ASCII character; a run that looks like a
//! number but is not one (`1e`, `1.5.3`, `-x`) is a symbol; `?x` and `$?x` are variables and
//! `?*x*` / `$?*x*` globals; `[x]` is an instance name. Anything the scanner cannot read becomes
//! an [`TokenKind::Unknown`] token, so lexing never fails.

use crate::source::Span;
use logos::Logos;

/// What a token is. Its text is `source[span]`; values are decoded by [`Token`]'s helpers.
#[derive(Logos, Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[logos(skip r"[ \t\n\r\x0c]+")]
#[logos(skip(r";[^\n\r]*", allow_greedy = true))]
pub enum TokenKind {
    #[token("(")]
    LParen,
    #[token(")")]
    RParen,
    /// `~`, the not-constraint.
    #[token("~")]
    Tilde,
    /// `|`, the or-constraint.
    #[token("|")]
    Bar,
    /// `&`, the and-constraint.
    #[token("&")]
    Amp,
    /// A string literal, quotes included.
    #[regex(r#""([^"\\]|\\(.|\n))*""#, allow_greedy = true)]
    String,
    /// A string that reaches the end of the input without its closing quote.
    #[regex(r#""([^"\\]|\\(.|\n))*\\?"#, allow_greedy = true)]
    UnterminatedString,
    #[regex(r"[+-]?[0-9]+", priority = 20)]
    Integer,
    #[regex(r"[+-]?([0-9]+\.[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?", priority = 20)]
    #[regex(r"[+-]?[0-9]+[eE][+-]?[0-9]+", priority = 20)]
    Float,
    /// `[name]`.
    #[regex(
        r#"\[[^<"()&|~ ;\x00-\x20\x7f]+\]"#,
        priority = 20,
        allow_greedy = true
    )]
    InstanceName,
    #[regex(
        r#"[^<"()&|~ ;\x00-\x20\x7f?$][^<"()&|~ ;\x00-\x20\x7f]*"#,
        priority = 2,
        allow_greedy = true
    )]
    #[regex(
        r#"\$([^?<"()&|~ ;\x00-\x20\x7f][^<"()&|~ ;\x00-\x20\x7f]*)?"#,
        priority = 2,
        allow_greedy = true
    )]
    #[regex(r#"<[^<"()&|~ ;\x00-\x20\x7f]*"#, priority = 2, allow_greedy = true)]
    Symbol,
    /// `?name`; also `?*name*`, which [`Token::classify`] turns into [`TokenKind::GlobalVar`].
    #[regex(
        r#"\?([A-Za-z*]|[^\x00-\x7f])[^<"()&|~ ;\x00-\x20\x7f]*"#,
        allow_greedy = true
    )]
    SfVar,
    #[regex(
        r#"\$\?([A-Za-z*]|[^\x00-\x7f])[^<"()&|~ ;\x00-\x20\x7f]*"#,
        allow_greedy = true
    )]
    MfVar,
    /// `?*name*`.
    GlobalVar,
    /// `$?*name*`.
    MfGlobalVar,
    /// `?`, the single-field wildcard.
    #[token("?")]
    SfWildcard,
    /// `$?`, the multifield wildcard.
    #[token("$?")]
    MfWildcard,
    /// A character the CLIPS scanner cannot read (a non-printable ASCII control character).
    #[regex(r"[\x00-\x08\x0b\x0e-\x1f\x7f]")]
    Unknown,
    /// End of input; always the last token.
    Eof,
}

/// One token: its kind and where it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Token {
    pub kind: TokenKind,
    pub span: Span,
}

impl TokenKind {
    /// True for tokens that carry a constant value (symbol, string, number, instance name).
    pub fn is_constant(self) -> bool {
        matches!(
            self,
            TokenKind::Symbol
                | TokenKind::String
                | TokenKind::UnterminatedString
                | TokenKind::Integer
                | TokenKind::Float
                | TokenKind::InstanceName
        )
    }

    /// True for `?x`, `$?x`, `?*x*` and `$?*x*`.
    pub fn is_variable(self) -> bool {
        matches!(
            self,
            TokenKind::SfVar | TokenKind::MfVar | TokenKind::GlobalVar | TokenKind::MfGlobalVar
        )
    }
}

/// Splits `text` into tokens, ending with one [`TokenKind::Eof`] token. Never fails.
pub fn tokenize(text: &str) -> Vec<Token> {
    tokenize_at(text, 0)
}

/// Like [`tokenize`], for a piece of a larger text starting at byte `base` of it.
pub fn tokenize_at(text: &str, base: u32) -> Vec<Token> {
    let mut tokens = Vec::with_capacity(text.len() / 4 + 1);
    let mut offset = 0usize;
    'restart: loop {
        let mut lexer = TokenKind::lexer(&text[offset..]);
        while let Some(result) = lexer.next() {
            let (start, end) = (offset + lexer.span().start, offset + lexer.span().end);
            let kind = match result {
                Ok(kind) => classify(kind, &text[start..end]),
                Err(()) => TokenKind::Unknown,
            };
            // A byte that was not UTF-8 (read as U+FFFD) cannot start a token, as in CLIPS;
            // inside a symbol it is part of the symbol.
            if kind == TokenKind::Symbol && text[start..].starts_with(INVALID) {
                let after = start + INVALID.len_utf8();
                tokens.push(Token {
                    kind: TokenKind::Unknown,
                    span: span(base, start, after),
                });
                if after < end {
                    offset = after;
                    continue 'restart;
                }
                continue;
            }
            tokens.push(Token {
                kind,
                span: span(base, start, end),
            });
        }
        break;
    }
    let end = base + text.len() as u32;
    tokens.push(Token {
        kind: TokenKind::Eof,
        span: Span::point(end),
    });
    tokens
}

/// What [`crate::source::SourceFile::from_bytes`] puts in place of bytes that are not UTF-8.
const INVALID: char = '\u{FFFD}';

fn span(base: u32, start: usize, end: usize) -> Span {
    Span::new(base + start as u32, base + end as u32)
}

/// Turns `?*x*` variables into globals (the scanner's rule: a name that starts and ends with `*`
/// and is longer than one character).
fn classify(kind: TokenKind, text: &str) -> TokenKind {
    let global_name = |name: &str| name.len() > 1 && name.starts_with('*') && name.ends_with('*');
    match kind {
        TokenKind::SfVar if global_name(&text[1..]) => TokenKind::GlobalVar,
        TokenKind::MfVar if global_name(&text[2..]) => TokenKind::MfGlobalVar,
        other => other,
    }
}

/// The name of a variable token without its sigils: `?x` → `x`, `$?x` → `x`, `?*g*` → `g`.
pub fn variable_name(kind: TokenKind, text: &str) -> &str {
    match kind {
        TokenKind::SfVar => &text[1..],
        TokenKind::MfVar => &text[2..],
        TokenKind::GlobalVar => &text[2..text.len() - 1],
        TokenKind::MfGlobalVar => &text[3..text.len() - 1],
        _ => text,
    }
}

/// The contents of a string token: quotes removed, each `\c` replaced by `c`.
pub fn unescape_string(text: &str) -> String {
    let body = text.strip_prefix('"').unwrap_or(text);
    let body = body
        .strip_suffix('"')
        .filter(|_| text.len() >= 2)
        .unwrap_or(body);
    let mut out = String::with_capacity(body.len());
    let mut chars = body.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            if let Some(next) = chars.next() {
                out.push(next);
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// The value of an integer token. Out-of-range values saturate, as C's `strtoll` does; the
/// boolean is true when that happened (CLIPS warns `[SCANNER1]`).
pub fn parse_integer(text: &str) -> (i64, bool) {
    match text.parse::<i64>() {
        Ok(v) => (v, false),
        Err(_) => (
            if text.starts_with('-') {
                i64::MIN
            } else {
                i64::MAX
            },
            true,
        ),
    }
}

/// The value of a float token.
pub fn parse_float(text: &str) -> f64 {
    text.parse::<f64>().unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;
    use TokenKind::*;

    fn kinds(text: &str) -> Vec<(TokenKind, &str)> {
        tokenize(text)
            .into_iter()
            .filter(|t| t.kind != Eof)
            .map(|t| (t.kind, &text[t.span.range()]))
            .collect()
    }

    #[test]
    fn punctuation_and_atoms() {
        assert_eq!(
            kinds(r#"(a "s" 1 -2 3.5 [i] ~ | &)"#),
            vec![
                (LParen, "("),
                (Symbol, "a"),
                (String, "\"s\""),
                (Integer, "1"),
                (Integer, "-2"),
                (Float, "3.5"),
                (InstanceName, "[i]"),
                (Tilde, "~"),
                (Bar, "|"),
                (Amp, "&"),
                (RParen, ")"),
            ]
        );
    }

    #[test]
    fn number_lookalikes_are_symbols() {
        for text in [
            "1e", "1.5.3", "-x", "+", "-", ".", "1abc", "+-5", "5e+", ".e5",
        ] {
            assert_eq!(kinds(text), vec![(Symbol, text)], "{text}");
        }
        for text in ["1.", ".5", "1e5", "1.e5", "-1.5E-3", "+.5"] {
            assert_eq!(kinds(text), vec![(Float, text)], "{text}");
        }
    }

    #[test]
    fn variables_wildcards_and_globals() {
        assert_eq!(
            kinds("?x $?y ? $? ?*g* $?*h* ?* ?1 $a $"),
            vec![
                (SfVar, "?x"),
                (MfVar, "$?y"),
                (SfWildcard, "?"),
                (MfWildcard, "$?"),
                (GlobalVar, "?*g*"),
                (MfGlobalVar, "$?*h*"),
                (SfVar, "?*"),
                (SfWildcard, "?"),
                (Integer, "1"),
                (Symbol, "$a"),
                (Symbol, "$"),
            ]
        );
        assert_eq!(variable_name(GlobalVar, "?*g*"), "g");
        assert_eq!(variable_name(MfVar, "$?rest"), "rest");
    }

    #[test]
    fn delimiters_split_symbols() {
        assert_eq!(
            kinds("a<b ?x&~red|blue <- <= =>"),
            vec![
                (Symbol, "a"),
                (Symbol, "<b"),
                (SfVar, "?x"),
                (Amp, "&"),
                (Tilde, "~"),
                (Symbol, "red"),
                (Bar, "|"),
                (Symbol, "blue"),
                (Symbol, "<-"),
                (Symbol, "<="),
                (Symbol, "=>"),
            ]
        );
        assert_eq!(
            kinds(":(=(?f:slot"),
            vec![
                (Symbol, ":"),
                (LParen, "("),
                (Symbol, "="),
                (LParen, "("),
                (SfVar, "?f:slot"),
            ]
        );
    }

    #[test]
    fn comments_and_whitespace_are_skipped() {
        assert_eq!(
            kinds("a ; comment ( \"\n\tb\x0cc"),
            vec![(Symbol, "a"), (Symbol, "b"), (Symbol, "c")]
        );
    }

    #[test]
    fn strings_keep_escapes_until_decoded() {
        let text = r#""a\"b\\c\n""#;
        assert_eq!(kinds(text), vec![(String, text)]);
        assert_eq!(unescape_string(text), "a\"b\\cn");
        assert_eq!(kinds("\"abc"), vec![(UnterminatedString, "\"abc")]);
        assert_eq!(unescape_string("\"abc"), "abc");
    }

    #[test]
    fn control_characters_are_unknown_tokens() {
        assert_eq!(
            kinds("a\x01b"),
            vec![(Symbol, "a"), (Unknown, "\x01"), (Symbol, "b")]
        );
        assert_eq!(kinds("\x0b"), vec![(Unknown, "\x0b")]);
    }

    #[test]
    fn unicode_symbols_and_instance_names() {
        assert_eq!(
            kinds("é→x ?ñ [a]b [a]]"),
            vec![
                (Symbol, "é→x"),
                (SfVar, "?ñ"),
                (Symbol, "[a]b"),
                (InstanceName, "[a]]"),
            ]
        );
    }

    #[test]
    fn replaced_bytes_cannot_start_a_token() {
        assert_eq!(
            kinds("\u{FFFD}ab c\u{FFFD}"),
            vec![(Unknown, "\u{FFFD}"), (Symbol, "ab"), (Symbol, "c\u{FFFD}"),]
        );
    }

    #[test]
    fn integer_overflow_saturates() {
        assert_eq!(parse_integer("99999999999999999999"), (i64::MAX, true));
        assert_eq!(parse_integer("-99999999999999999999"), (i64::MIN, true));
        assert_eq!(parse_integer("+42"), (42, false));
    }
}
