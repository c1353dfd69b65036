use super::{Diagnostic, Severity};
use crate::source::SourceFile;
use std::fmt::Write;

/// Where CLIPS says an error happened. CLIPS names the file and line only while a file is
/// being loaded; in a batch or at the prompt it prints neither.
#[derive(Clone, Copy, Debug)]
pub enum ClipsLocation<'a> {
    /// Loading `file`: the message is prefixed with `file, Line N: `.
    Loading(&'a SourceFile),
    /// A command (batch or console): no location prefix.
    Command,
}

/// The text CLIPS 6.4 prints for `diag`, byte for byte:
///
/// ```text
///
/// [PRNTUTIL2] rules.clp, Line 3: Syntax Error:  Check appropriate syntax for defrule.
///
/// ERROR:
/// (defrule MAIN::r
///    (a)
/// ```
pub fn render_clips(diag: &Diagnostic, location: ClipsLocation<'_>) -> String {
    let mut out = String::new();
    if diag.is_reported() {
        if let Some(echo) = &diag.echo {
            out.push_str("\nERROR:\n");
            out.push_str(echo);
            out.push('\n');
        }
        return out;
    }
    let warning = diag.severity == Severity::Warning;
    if diag.newline_before {
        out.push('\n');
    }
    if let Some(id) = diag.id {
        let _ = write!(out, "[{id}] ");
    }
    if let ClipsLocation::Loading(file) = location {
        let line = clips_line(file, diag);
        let sep = if warning { ',' } else { ':' };
        let _ = write!(out, "{}, Line {}{sep} ", file.name(), line);
    }
    if warning {
        out.push_str("WARNING: ");
    }
    out.push_str(&diag.message);
    out.push('\n');
    for next in &diag.follow_up {
        out.push_str(&render_clips(next, location));
    }
    if let Some(echo) = &diag.echo {
        out.push_str("\nERROR:\n");
        out.push_str(echo);
        out.push('\n');
    }
    out
}

/// CLIPS's line count at the moment it reported: the line of the last character of the token
/// it stopped at.
pub fn clips_line(file: &SourceFile, diag: &Diagnostic) -> u32 {
    clips_line_at(file, diag.span)
}

/// The line of the last character of `span` (CLIPS counts lines as it reads tokens).
pub fn clips_line_at(file: &SourceFile, span: crate::source::Span) -> u32 {
    let at = if span.is_empty() {
        span.start
    } else {
        span.end - 1
    };
    file.line_of(at)
}

/// A diagnostic bound to its source, for miette's renderers (underlined code, line and
/// column). The CLI enables miette's `fancy` feature; libraries only see this type.
#[derive(Debug)]
pub struct Report {
    diag: Diagnostic,
    source: miette::NamedSource<String>,
    text: String,
}

impl Report {
    pub fn new(diag: Diagnostic, file: &SourceFile) -> Report {
        // miette prints the id (`code`) above the message.
        let text = diag.message.trim_start().to_string();
        let source = miette::NamedSource::new(file.name(), file.text().to_string());
        Report { diag, source, text }
    }

    pub fn diagnostic(&self) -> &Diagnostic {
        &self.diag
    }
}

impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

impl std::error::Error for Report {}

impl miette::Diagnostic for Report {
    fn code<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        self.diag
            .id
            .map(|id| Box::new(id) as Box<dyn std::fmt::Display>)
    }

    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.diag.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        })
    }

    fn help<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        self.diag
            .help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn std::fmt::Display>)
    }

    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(&self.source)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        let primary = miette::LabeledSpan::new_primary_with_span(
            self.diag.label.clone(),
            self.diag.span.range(),
        );
        let related = self.diag.related.iter().map(|(span, note)| {
            miette::LabeledSpan::new_with_span(Some(note.clone()), span.range())
        });
        Some(Box::new(std::iter::once(primary).chain(related)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnostic::Diagnostic;
    use crate::source::Span;

    #[test]
    fn clips_layout_with_file_and_echo() {
        let file = SourceFile::new("e3.clp", "(deftemplate foo\n (slot))\n");
        let mut d = Diagnostic::syntax("deftemplate", Span::new(23, 24));
        d.echo = Some("(deftemplate MAIN::foo\n   (slot )".into());
        assert_eq!(
            render_clips(&d, ClipsLocation::Loading(&file)),
            "\n[PRNTUTIL2] e3.clp, Line 2: Syntax Error:  Check appropriate syntax for deftemplate.\n\nERROR:\n(deftemplate MAIN::foo\n   (slot )\n"
        );
        assert_eq!(
            render_clips(&d, ClipsLocation::Command),
            "\n[PRNTUTIL2] Syntax Error:  Check appropriate syntax for deftemplate.\n\nERROR:\n(deftemplate MAIN::foo\n   (slot )\n"
        );
    }
}
