//! Cutting typed lines into commands: a command is complete at the end of a line once every
//! parenthesis it opened is closed and no string is left open, so a construct spans as many
//! lines as it needs (with the continuation prompt) and `(a) (b` waits for `b`'s `)`.
//!
//! CLIPS's console cuts differently (`clipsx_lang::command::CommandSplitter`): it stops at the
//! line that closes the first form and drops what follows. The REPL runs every form of a
//! command instead, so it waits for all of them.

/// Where the text typed so far stands.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Scan {
    /// Open parentheses (a stray `)` does not go below zero: the reader reports it).
    depth: u32,
    in_string: bool,
    /// Something other than white space and comments was seen.
    content: bool,
}

/// Scans `text` from the start (strings with `\` escapes, `;` comments to the line's end).
fn scan(text: &str) -> Scan {
    let mut s = Scan::default();
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        if s.in_string {
            match c {
                '\\' => {
                    chars.next();
                }
                '"' => s.in_string = false,
                _ => {}
            }
            continue;
        }
        match c {
            ';' => {
                for c in chars.by_ref() {
                    if c == '\n' {
                        break;
                    }
                }
            }
            '"' => {
                s.in_string = true;
                s.content = true;
            }
            '(' => {
                s.depth += 1;
                s.content = true;
            }
            ')' => {
                s.depth = s.depth.saturating_sub(1);
                s.content = true;
            }
            c if c.is_whitespace() => {}
            _ => s.content = true,
        }
    }
    s
}

/// The text typed so far that does not make a complete command yet.
#[derive(Default)]
pub struct Session {
    pending: String,
}

impl Session {
    /// True when no unfinished command is waiting (the prompt is `CLIPS> `).
    pub fn is_empty(&self) -> bool {
        self.pending.is_empty()
    }

    /// The lines of the unfinished command.
    pub fn pending(&self) -> &str {
        &self.pending
    }

    /// Adds a typed line (a line from the history may hold several); returns the command
    /// when it is complete.
    pub fn push_line(&mut self, line: &str) -> Option<String> {
        self.pending.push_str(line);
        self.pending.push('\n');
        let s = scan(&self.pending);
        if !s.content {
            // Only blanks and comments: nothing to run, nothing to continue.
            self.pending.clear();
            return None;
        }
        if s.depth > 0 || s.in_string {
            return None;
        }
        Some(std::mem::take(&mut self.pending))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_command_is_complete_when_its_parentheses_balance() {
        let mut s = Session::default();
        assert_eq!(s.push_line("(deftemplate person"), None);
        assert!(!s.is_empty());
        assert_eq!(
            s.push_line("  (slot name))").as_deref(),
            Some("(deftemplate person\n  (slot name))\n")
        );
        assert!(s.is_empty());
        assert_eq!(s.push_line("(a) (b)").as_deref(), Some("(a) (b)\n"));
        assert_eq!(s.push_line("abc").as_deref(), Some("abc\n"));
    }

    #[test]
    fn every_form_of_the_command_must_be_closed() {
        let mut s = Session::default();
        assert_eq!(s.push_line("(a) (b"), None);
        assert_eq!(s.push_line(" c)").as_deref(), Some("(a) (b\n c)\n"));
    }

    #[test]
    fn parentheses_in_strings_and_comments_do_not_count() {
        let mut s = Session::default();
        assert_eq!(
            s.push_line(r#"(printout t "(" crlf)"#).as_deref(),
            Some("(printout t \"(\" crlf)\n")
        );
        assert_eq!(s.push_line("(a ; (b"), None);
        assert_eq!(s.push_line(")").as_deref(), Some("(a ; (b\n)\n"));
        assert_eq!(s.push_line(r#"(b "x\")"#), None, "an escaped quote");
        assert_eq!(s.push_line(r#"")"#).as_deref(), Some("(b \"x\\\")\n\")\n"));
    }

    #[test]
    fn a_string_continues_over_lines() {
        let mut s = Session::default();
        assert_eq!(s.push_line("\"abc"), None);
        assert_eq!(s.push_line("def\"").as_deref(), Some("\"abc\ndef\"\n"));
    }

    #[test]
    fn blank_and_comment_lines_are_dropped() {
        let mut s = Session::default();
        assert_eq!(s.push_line("   "), None);
        assert_eq!(s.push_line("; a note"), None);
        assert!(s.is_empty());
    }

    #[test]
    fn a_stray_closing_parenthesis_is_a_command_for_the_reader_to_report() {
        let mut s = Session::default();
        assert_eq!(s.push_line(")").as_deref(), Some(")\n"));
        assert_eq!(s.push_line("(a))").as_deref(), Some("(a))\n"));
    }
}
