//! The left-hand side of a rule: conditional elements, patterns and field constraints.

use super::expr::{Expr, Literal, Name};
use crate::source::Span;

#[derive(Clone, Debug, PartialEq)]
pub struct CondElem {
    pub kind: CondElemKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum CondElemKind {
    Pattern(Pattern),
    And(Vec<CondElem>),
    Or(Vec<CondElem>),
    Not(Box<CondElem>),
    Exists(Vec<CondElem>),
    Forall(Vec<CondElem>),
    Logical(Vec<CondElem>),
    Test(Expr),
}

/// `[?f <-] (relation item*)`: an ordered pattern, a template pattern, or an `object` pattern.
/// Which one it is depends on the templates, so the reader keeps the shape and the compiler
/// decides.
#[derive(Clone, Debug, PartialEq)]
pub struct Pattern {
    /// The fact-address variable of `?f <- (...)`, without the `?`.
    pub binding: Option<Name>,
    pub relation: Name,
    pub items: Vec<PatternItem>,
}

impl Pattern {
    /// Every term of every field's (or slot's) constraints, in written order.
    pub fn terms(&self) -> impl Iterator<Item = &Term> {
        self.items
            .iter()
            .flat_map(|item| match item {
                PatternItem::Field(c) => std::slice::from_ref(c),
                PatternItem::Slot(s) => s.constraints.as_slice(),
            })
            .flat_map(|c| c.alternatives.iter().flatten())
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum PatternItem {
    /// A field of an ordered pattern.
    Field(Constraint),
    /// `(slot constraint*)` of a template pattern.
    Slot(SlotPattern),
}

#[derive(Clone, Debug, PartialEq)]
pub struct SlotPattern {
    pub name: Name,
    pub constraints: Vec<Constraint>,
    pub span: Span,
}

/// A connected constraint: alternatives separated by `|`, each a conjunction of terms joined
/// by `&`. `&` binds tighter than `|`, as in CLIPS: `?x&red|blue` is `[[?x, red], [blue]]`
/// before the compiler applies CLIPS's rule that a leading variable binds the whole field.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    pub alternatives: Vec<Vec<Term>>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    /// Written with a leading `~`.
    pub negated: bool,
    pub kind: TermKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum TermKind {
    Literal(Literal),
    /// `?x`
    Variable(String),
    /// `$?x`
    MultiVariable(String),
    /// `?`
    Wildcard,
    /// `$?`
    MultiWildcard,
    /// `:(...)`
    Predicate(Expr),
    /// `=(...)`
    ReturnValue(Expr),
}
