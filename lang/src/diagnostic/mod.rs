//! Diagnostics: what went wrong, where, and under which CLIPS error id.
//!
//! A [`Diagnostic`] holds data only; two renderers turn it into text. [`render_clips`] prints
//! exactly what CLIPS 6.4 prints (`[PRNTUTIL2] file.clp, Line 3: Syntax Error: ...` followed by
//! the `ERROR:` echo of the construct); [`Report`] adapts it to miette, which underlines the
//! offending code with file, line and column.

mod id;
mod render;

pub use id::ErrorId;
pub use render::{clips_line, clips_line_at, render_clips, ClipsLocation, Report};

use crate::source::Span;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    Error,
    Warning,
}

/// One problem found while reading (or, in the runtime, compiling or running) CLIPS code.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    pub severity: Severity,
    /// The CLIPS error id, where CLIPS has one.
    pub id: Option<ErrorId>,
    /// The message exactly as CLIPS words it, without the id prefix.
    pub message: String,
    /// Where the problem was detected: the token CLIPS stopped at.
    pub span: Span,
    /// A short note shown under the underline (clipsx's own wording).
    pub label: Option<String>,
    /// Other places worth showing, e.g. where an unclosed form was opened.
    pub related: Vec<(Span, String)>,
    pub help: Option<String>,
    /// The construct text CLIPS echoes after `ERROR:` (its pretty-print buffer at the point of
    /// failure); `None` for errors outside a construct.
    pub echo: Option<String>,
    /// CLIPS starts most error reports with an empty line; a few (warnings, `[COMMLINE1]`)
    /// start directly.
    pub newline_before: bool,
    /// Further reports CLIPS prints for the same failure, before the echo (a query function
    /// adds its own syntax error to the one of its failed action).
    pub follow_up: Vec<Diagnostic>,
}

impl Diagnostic {
    pub fn error(id: Option<ErrorId>, message: impl Into<String>, span: Span) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            id,
            message: message.into(),
            span,
            label: None,
            related: Vec::new(),
            help: None,
            echo: None,
            newline_before: true,
            follow_up: Vec::new(),
        }
    }

    pub fn warning(id: Option<ErrorId>, message: impl Into<String>, span: Span) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            newline_before: false,
            ..Diagnostic::error(id, message, span)
        }
    }

    /// A failure already reported (an evaluation error while reading): CLIPS prints only the
    /// `ERROR:` echo of the construct after it.
    pub fn reported(span: Span) -> Diagnostic {
        Diagnostic {
            newline_before: false,
            ..Diagnostic::error(None, "", span)
        }
        .with_label("this failed (reported above)")
    }

    /// True for [`Diagnostic::reported`]: there is no message of its own to print.
    pub fn is_reported(&self) -> bool {
        self.id.is_none() && self.message.is_empty()
    }

    /// Drops the empty line CLIPS prints before most reports.
    pub fn without_newline(mut self) -> Diagnostic {
        self.newline_before = false;
        self
    }

    /// `[PRNTUTIL2] Syntax Error:  Check appropriate syntax for <what>.`
    pub fn syntax(what: &str, span: Span) -> Diagnostic {
        Diagnostic::error(Some(ErrorId::PRNTUTIL2), syntax_message(what), span)
    }

    /// Whether this is [`Diagnostic::syntax`]'s error for `what`.
    pub fn is_syntax_error_for(&self, what: &str) -> bool {
        self.id == Some(ErrorId::PRNTUTIL2) && self.message == syntax_message(what)
    }

    pub fn with_label(mut self, label: impl Into<String>) -> Diagnostic {
        self.label = Some(label.into());
        self
    }

    pub fn with_related(mut self, span: Span, note: impl Into<String>) -> Diagnostic {
        self.related.push((span, note.into()));
        self
    }

    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

fn syntax_message(what: &str) -> String {
    format!("Syntax Error:  Check appropriate syntax for {what}.")
}
