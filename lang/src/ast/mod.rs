//! The abstract syntax tree. Every node carries the byte span of the text it came from.
//!
//! The tree is syntactic: names are not resolved, and a form whose meaning depends on the
//! templates (an ordered vs a template pattern, a slot vs a nested call in `assert`) keeps its
//! written shape for the compiler to interpret.

pub mod construct;
pub mod expr;
pub mod pattern;

pub use construct::*;
pub use expr::*;
pub use pattern::*;

use crate::source::Span;

/// One top-level form of a batch file or console command.
// The reader hands out one item at a time and its caller consumes it at once: boxing the
// larger variant would cost an allocation per construct and save nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    Construct(Construct),
    /// A function call, variable or constant given as a command.
    Expr(Expr),
}

impl Item {
    pub fn span(&self) -> Span {
        match self {
            Item::Construct(c) => c.span,
            Item::Expr(e) => e.span,
        }
    }
}
