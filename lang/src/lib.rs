//! The CLIPS 6.4 reader: text → tokens → a span-carrying AST, with CLIPS-exact diagnostics.
//!
//! This crate never evaluates anything. It is used by the runtime's loader, by
//! `clipsx check`, and by anything else that needs to read CLIPS code (a formatter, an LSP).
//!
//! ```
//! use clipsx_lang::{parse_file, source::SourceFile};
//!
//! let file = SourceFile::new("demo.clp", "(defrule hello (greeting ?x) => (printout t ?x crlf))");
//! let (constructs, diagnostics) = parse_file(&file);
//! assert_eq!(constructs.len(), 1);
//! assert!(diagnostics.is_empty());
//! assert_eq!(
//!     constructs[0].pretty,
//!     "(defrule MAIN::hello\n   (greeting ?x)\n   =>\n   (printout t ?x crlf))\n"
//! );
//! ```

pub mod ast;
pub mod classes;
pub mod command;
pub mod diagnostic;
pub mod lexer;
pub mod number;
pub mod parser;
pub mod pretty;
pub mod source;

pub use diagnostic::Diagnostic;
pub use parser::{AcceptAll, Arity, ParseEnv, Parser};
pub use source::{SourceFile, Span};

/// Reads every construct of a file without resolving any name (what `clipsx check` does).
pub fn parse_file(file: &SourceFile) -> (Vec<ast::Construct>, Vec<Diagnostic>) {
    Parser::new(file).parse_constructs(&mut AcceptAll)
}

/// Every syntax diagnostic of a file of constructs and/or commands (what `clipsx check`
/// reports). Each top-level form is read on its own, so an error in one never hides the
/// next; names are not resolved, so a file that uses templates or functions defined
/// elsewhere still checks.
pub fn check_file(file: &SourceFile) -> Vec<Diagnostic> {
    let mut parser = Parser::new(file);
    let forms = command::top_level_forms(parser.tokens());
    let mut diags = Vec::new();
    for form in forms {
        parser.seek_token(form.first);
        let open = parser.tokens()[form.first].span;
        let result = parser.next_command(&mut AcceptAll);
        diags.append(&mut parser.take_warnings());
        let mut error = match result {
            Some(Err(d)) => Some(d),
            _ => None,
        };
        while error.is_none() {
            match parser.continue_construct(&mut AcceptAll) {
                Some(Err(d)) => error = Some(d),
                Some(Ok(_)) => {}
                None => break,
            }
        }
        if let Some(mut d) = error {
            if !form.closed {
                d = d.with_related(open, "this `(` is never closed");
            }
            diags.push(d);
        }
    }
    diags
}
