//! The pretty-print buffer: the canonical text of a construct, built while it is read.
//!
//! CLIPS records each construct's text as its parser consumes tokens, inserting line breaks and
//! indentation at fixed points of each construct's grammar; the buffer is what `ppdefrule` and
//! friends print, and what follows `ERROR:` when a construct fails to parse. The reader keeps
//! the same buffer so both come out byte-identical.

/// Text plus the two most recent save positions (so the last one or two saves can be undone,
/// as when a space written after a token turns out to precede a `)`).
#[derive(Clone, Debug, Default)]
pub struct PrettyBuffer {
    text: String,
    backup_once: usize,
    backup_twice: usize,
    indent: usize,
    enabled: bool,
}

impl PrettyBuffer {
    pub fn new() -> PrettyBuffer {
        PrettyBuffer {
            enabled: true,
            ..PrettyBuffer::default()
        }
    }

    /// Empties the buffer and resets the indentation (the start of a new construct).
    pub fn clear(&mut self) {
        self.text.clear();
        self.backup_once = 0;
        self.backup_twice = 0;
        self.indent = 0;
        self.enabled = true;
    }

    /// Appends `s`, remembering where it started.
    pub fn save(&mut self, s: &str) {
        if !self.enabled {
            return;
        }
        self.backup_twice = self.backup_once;
        self.backup_once = self.text.len();
        self.text.push_str(s);
    }

    /// Removes the most recent save (only one level of history is kept after a backup).
    pub fn backup(&mut self) {
        if !self.enabled {
            return;
        }
        self.text.truncate(self.backup_once);
        self.backup_once = self.backup_twice;
    }

    /// Removes the last two saves and saves `s`: how CLIPS ends a list, where the space saved
    /// for a next item and the token that turned out to end the list give way to the closer.
    pub fn rewrite_tail(&mut self, s: &str) {
        self.backup();
        self.backup();
        self.save(s);
    }

    /// A newline followed by the current indentation.
    pub fn newline(&mut self) {
        if !self.enabled {
            return;
        }
        let mut s = String::with_capacity(self.indent + 1);
        s.push('\n');
        s.extend(std::iter::repeat_n(' ', self.indent));
        self.save(&s);
    }

    pub fn indent_by(&mut self, n: usize) {
        self.indent += n;
    }

    pub fn outdent_by(&mut self, n: usize) {
        self.indent = self.indent.saturating_sub(n);
    }

    pub fn set_indent(&mut self, n: usize) {
        self.indent = n;
    }

    pub fn indent(&self) -> usize {
        self.indent
    }

    /// Stops recording (CLIPS does this inside forms it does not pretty-print).
    pub fn set_enabled(&mut self, on: bool) {
        self.enabled = on;
    }

    pub fn is_enabled(&self) -> bool {
        self.enabled
    }

    pub fn as_str(&self) -> &str {
        &self.text
    }

    pub fn take(&mut self) -> String {
        let s = std::mem::take(&mut self.text);
        self.clear();
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backup_removes_the_last_save() {
        let mut pp = PrettyBuffer::new();
        pp.save("(slot");
        pp.save(" ");
        pp.save("a");
        pp.backup();
        assert_eq!(pp.as_str(), "(slot ");
        pp.backup();
        assert_eq!(pp.as_str(), "(slot");
    }

    #[test]
    fn newline_indents() {
        let mut pp = PrettyBuffer::new();
        pp.save("(defrule r");
        pp.indent_by(3);
        pp.newline();
        pp.save("(a)");
        assert_eq!(pp.as_str(), "(defrule r\n   (a)");
    }
}
