//! CLIPS's reader errors that several parsers report, each with its id and exact wording.

use crate::diagnostic::{Diagnostic, ErrorId};
use crate::source::Span;

/// `[PRCCODE7] Duplicate parameter names not allowed.`
pub(super) fn duplicate_parameter(span: Span) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("PRCCODE", 7)),
        "Duplicate parameter names not allowed.",
        span,
    )
    .without_newline()
}

/// `[PRCCODE8] No parameters allowed after wildcard parameter.`
pub(super) fn parameter_after_wildcard(span: Span) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("PRCCODE", 8)),
        "No parameters allowed after wildcard parameter.",
        span,
    )
    .without_newline()
}

/// `[TMPLTDEF1] Invalid slot 's' not defined in corresponding deftemplate 't'.`
pub(super) fn invalid_slot(slot: &str, template: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("TMPLTDEF", 1)),
        format!("Invalid slot '{slot}' not defined in corresponding deftemplate '{template}'."),
        span,
    )
}

/// `[PRNTUTIL5] The <what> has already been parsed.` (`what` is e.g. `slot 'a'`).
pub(super) fn already_parsed(what: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("PRNTUTIL", 5)),
        format!("The {what} has already been parsed."),
        span,
    )
}

/// `[PRNTUTIL1] Unable to find <kind> '<name>'.`
pub(super) fn unable_to_find(kind: &str, name: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("PRNTUTIL", 1)),
        format!("Unable to find {kind} '{name}'."),
        span,
    )
    .without_newline()
}
