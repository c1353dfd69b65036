//! Where one command ends: the rules CLIPS's console and `batch` use to cut input into
//! commands, and the extents of top-level forms for tools that read a whole file.
//!
//! CLIPS executes a command as soon as a line ends with its parentheses balanced, and runs only
//! the first form of that text: `(printout t "A" crlf) (printout t "B" crlf)` on one line
//! prints only `A`. [`CommandSplitter`] reproduces that exactly, including its quirks (a stray
//! `)` completes the command at the end of the line; an atom completes it at the end of its
//! line whatever follows).

use crate::lexer::{Token, TokenKind};

/// Incremental command-completion state, fed one character at a time.
#[derive(Clone, Debug, Default)]
pub struct CommandSplitter {
    depth: u32,
    more_than_zero: bool,
    error: bool,
    mode: Mode,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Mode {
    #[default]
    Normal,
    String {
        escaped: bool,
    },
    Comment,
    /// An atom at depth 0 was seen: the command ends with this line.
    ToEndOfLine,
}

/// What a completed command looks like to CLIPS.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Completion {
    Complete,
    /// Complete, but it began with an unmatched `)`.
    CompleteWithError,
}

impl CommandSplitter {
    pub fn new() -> CommandSplitter {
        CommandSplitter::default()
    }

    /// Feeds one character; returns `Some` when the command is complete after it.
    pub fn push(&mut self, c: char) -> Option<Completion> {
        let newline = c == '\n' || c == '\r';
        match self.mode {
            Mode::String { escaped: true } => self.mode = Mode::String { escaped: false },
            Mode::String { escaped: false } => match c {
                '\\' => self.mode = Mode::String { escaped: true },
                '"' => {
                    self.mode = Mode::Normal;
                    if self.depth == 0 {
                        self.more_than_zero = true;
                    }
                }
                _ => {}
            },
            Mode::Comment => {
                if newline {
                    self.mode = Mode::Normal;
                    if self.more_than_zero && self.depth == 0 {
                        return self.finish();
                    }
                }
            }
            Mode::ToEndOfLine => {
                if newline {
                    return self.finish();
                }
            }
            Mode::Normal => match c {
                '\n' | '\r' => {
                    if self.error || (self.more_than_zero && self.depth == 0) {
                        return self.finish();
                    }
                }
                ' ' | '\x0c' | '\t' => {}
                '"' => self.mode = Mode::String { escaped: false },
                ';' => self.mode = Mode::Comment,
                '(' => {
                    if self.depth > 0 || !self.more_than_zero {
                        self.depth += 1;
                        self.more_than_zero = true;
                    }
                }
                ')' => {
                    if self.depth > 0 {
                        self.depth -= 1;
                    } else if !self.more_than_zero {
                        self.error = true;
                    }
                }
                _ => {
                    if self.depth == 0 && (!c.is_ascii() || c.is_ascii_graphic()) {
                        self.mode = Mode::ToEndOfLine;
                    }
                }
            },
        }
        None
    }

    fn finish(&mut self) -> Option<Completion> {
        let result = if self.error {
            Completion::CompleteWithError
        } else {
            Completion::Complete
        };
        *self = CommandSplitter::default();
        Some(result)
    }

    /// True while nothing but white space and comments has been fed.
    pub fn is_empty(&self) -> bool {
        !self.more_than_zero && self.depth == 0 && self.mode != Mode::ToEndOfLine
    }

    /// The depth of open parentheses (for a REPL's continuation prompt).
    pub fn depth(&self) -> u32 {
        self.depth
    }
}

/// The byte range of the next command of `text` from `start`, as a `batch` file is cut (see
/// [`batch_commands`]); `None` when no complete command is left.
pub fn next_batch_command(text: &str, start: usize) -> Option<std::ops::Range<usize>> {
    let rest = text.get(start..)?;
    let mut splitter = CommandSplitter::new();
    for (i, c) in rest.char_indices() {
        if splitter.push(c).is_some() {
            return Some(start..start + i + c.len_utf8());
        }
    }
    // CLIPS appends a newline at the end of the file.
    (!rest.is_empty() && splitter.push('\n').is_some()).then(|| start..text.len())
}

/// Byte ranges of the commands in `text`, as a `batch` file is cut. Text after the last
/// complete command (an unfinished form) is not included: CLIPS discards it.
pub fn batch_commands(text: &str) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut splitter = CommandSplitter::new();
    let mut start = 0;
    for (i, c) in text.char_indices() {
        if splitter.push(c).is_some() {
            out.push(start..i + c.len_utf8());
            start = i + c.len_utf8();
        }
    }
    // CLIPS appends a newline at the end of the file.
    if start < text.len() && splitter.push('\n').is_some() {
        out.push(start..text.len());
    }
    out
}

/// A top-level form found by balancing parentheses: an atom, a parenthesised form, or a
/// stray `)`. Token indices are half-open.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FormExtent {
    pub first: usize,
    pub end: usize,
    /// False when the input ends before the form's parentheses balance.
    pub closed: bool,
}

/// Splits a token stream into top-level forms (for tools that check every form of a file).
pub fn top_level_forms(tokens: &[Token]) -> Vec<FormExtent> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < tokens.len() && tokens[i].kind != TokenKind::Eof {
        let first = i;
        if tokens[i].kind == TokenKind::LParen {
            let mut depth = 0usize;
            let mut closed = false;
            while i < tokens.len() && tokens[i].kind != TokenKind::Eof {
                match tokens[i].kind {
                    TokenKind::LParen => depth += 1,
                    TokenKind::RParen => depth -= 1,
                    _ => {}
                }
                i += 1;
                if depth == 0 {
                    closed = true;
                    break;
                }
            }
            out.push(FormExtent {
                first,
                end: i,
                closed,
            });
        } else {
            i += 1;
            out.push(FormExtent {
                first,
                end: i,
                closed: true,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn commands(text: &str) -> Vec<&str> {
        batch_commands(text).into_iter().map(|r| &text[r]).collect()
    }

    #[test]
    fn a_command_ends_with_the_line_that_balances_it() {
        assert_eq!(commands("(a)\n(b\n c)\n"), vec!["(a)\n", "(b\n c)\n"]);
    }

    #[test]
    fn the_rest_of_a_line_belongs_to_the_first_command() {
        assert_eq!(commands("(a) (b)\n(c)\n"), vec!["(a) (b)\n", "(c)\n"]);
        assert_eq!(commands("(f\n x)) (g)\n"), vec!["(f\n x)) (g)\n"]);
    }

    #[test]
    fn atoms_strings_and_stray_parens_complete_at_end_of_line() {
        assert_eq!(
            commands("foo (bar\n\"s\"\n)\n"),
            vec!["foo (bar\n", "\"s\"\n", ")\n"]
        );
    }

    #[test]
    fn comments_and_blank_lines_do_not_make_commands() {
        assert_eq!(
            commands("; (x\n\n   \n(a) ; c\n"),
            vec!["; (x\n\n   \n(a) ; c\n"]
        );
    }

    #[test]
    fn strings_hide_parens_and_newlines() {
        assert_eq!(commands("(p \"(\n)\")\n"), vec!["(p \"(\n)\")\n"]);
    }

    #[test]
    fn an_unfinished_command_at_the_end_is_dropped() {
        assert_eq!(commands("(a)\n(b"), vec!["(a)\n"]);
        assert_eq!(commands("(a)"), vec!["(a)"], "EOF counts as a newline");
    }

    #[test]
    fn forms_balance_parentheses() {
        let tokens = crate::lexer::tokenize("(a (b)) c ) (d");
        let forms = top_level_forms(&tokens);
        assert_eq!(forms.len(), 4);
        assert_eq!(
            (forms[0].first, forms[0].end, forms[0].closed),
            (0, 6, true)
        );
        assert_eq!((forms[1].first, forms[1].end), (6, 7));
        assert_eq!(forms[2].end, 8);
        assert!(!forms[3].closed);
    }
}
