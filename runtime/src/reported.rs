//! A record of the diagnostics an environment reports, for hosts that turn them into
//! exceptions (the Python package): each one's CLIPS id, message and place. Recording is
//! off until a host turns it on; the printed text is unchanged either way.

use clipsx_lang::diagnostic::{clips_line, Diagnostic, Severity};

/// One reported diagnostic.
#[derive(Clone, Debug, PartialEq)]
pub struct Reported {
    /// The CLIPS error id (`PRNTUTIL2`), when the message has one.
    pub id: Option<String>,
    pub error: bool,
    pub message: String,
    /// The file being loaded, with CLIPS's line (the line of the token it stopped at) and
    /// the column of the problem's start.
    pub file: Option<String>,
    pub line: Option<u32>,
    pub column: Option<u32>,
    /// For text that is not a loaded file (a command), the byte offset of the problem in
    /// that text, for the host to turn into a line and column.
    pub offset: Option<u32>,
}

/// The diagnostics reported while recording was on.
#[derive(Default)]
pub(crate) struct ReportLog {
    pub on: bool,
    pub items: Vec<Reported>,
}

impl Reported {
    /// `diag` as reported while `file` was loading (or none); `positioned`: its span is a
    /// real place (run-time errors have none of their own).
    pub(crate) fn of(
        diag: &Diagnostic,
        file: Option<&clipsx_lang::SourceFile>,
        positioned: bool,
    ) -> Reported {
        let mut r = Reported {
            id: diag.id.map(|id| id.to_string()),
            error: diag.severity != Severity::Warning,
            message: diag.message.clone(),
            file: None,
            line: None,
            column: None,
            offset: None,
        };
        match file {
            Some(f) => {
                r.file = Some(f.name().to_string());
                r.line = Some(clips_line(f, diag));
                r.column = Some(f.line_col(diag.span.start).column);
            }
            None if positioned => r.offset = Some(diag.span.start),
            None => {}
        }
        r
    }
}

impl crate::Environment {
    /// Starts (or stops) recording the diagnostics this environment reports.
    pub fn record_diagnostics(&mut self, on: bool) {
        self.reported.on = on;
        if !on {
            self.reported.items.clear();
        }
    }

    /// The diagnostics recorded since the last call, oldest first.
    pub fn take_diagnostics(&mut self) -> Vec<Reported> {
        std::mem::take(&mut self.reported.items)
    }

    pub(crate) fn log_report(&mut self, diag: &Diagnostic, positioned: bool) {
        if !self.reported.on {
            return;
        }
        let file = self.loading.last().map(|l| l.file.clone());
        let r = Reported::of(diag, file.as_deref(), positioned);
        self.reported.items.push(r);
        for next in &diag.follow_up {
            let r = Reported::of(next, file.as_deref(), positioned);
            self.reported.items.push(r);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::Environment;

    fn recording() -> Environment {
        let mut env = Environment::new_raw();
        env.set_output(Box::new(crate::router::Capture::default()));
        env.record_diagnostics(true);
        env
    }

    #[test]
    fn a_load_error_is_recorded_with_its_file_line_and_column() {
        let mut env = recording();
        let text = "(deftemplate a (slot x))\n\n  (deftemplate b (slot))\n";
        assert!(!env.load_str(text));
        let d = env.take_diagnostics();
        assert!(!d.is_empty());
        let first = &d[0];
        assert!(first.error);
        assert_eq!(first.id.as_deref(), Some("PRNTUTIL2"));
        assert_eq!(first.file.as_deref(), Some("string"));
        assert_eq!(first.line, Some(3));
        assert_eq!(first.column, Some(23));
        assert_eq!(first.offset, None);
        // Taken: the log is empty until something else is reported.
        assert!(env.take_diagnostics().is_empty());
    }

    #[test]
    fn a_command_error_gives_its_offset_and_nothing_is_kept_when_off() {
        let mut env = recording();
        assert!(env.eval_str("  (deftemplate b (slot))").is_none());
        let d = env.take_diagnostics();
        assert_eq!(d[0].file, None);
        assert_eq!(d[0].offset, Some(22));
        env.record_diagnostics(false);
        assert!(env.eval_str("(deftemplate b (slot))").is_none());
        assert!(env.take_diagnostics().is_empty());
    }
}
