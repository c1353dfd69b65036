//! The constructs: one struct per `def*` form.

use super::expr::{Expr, Literal, Name};
use super::pattern::CondElem;
use crate::source::Span;

/// A construct as read, with its pretty-printed form (what CLIPS's `ppdef*` commands print).
#[derive(Clone, Debug, PartialEq)]
pub struct Construct {
    pub kind: ConstructKind,
    /// The whole construct, from its `(` to its `)`.
    pub span: Span,
    /// CLIPS's canonical text for the construct, built as it was read.
    pub pretty: String,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ConstructKind {
    Deftemplate(Deftemplate),
    Deffacts(Deffacts),
    Defrule(Defrule),
    Defglobal(Defglobal),
    Deffunction(Deffunction),
    Defmodule(Defmodule),
    Defgeneric(Defgeneric),
    Defmethod(Defmethod),
    /// `defclass`, `definstances`, `defmessage-handler`: read as balanced forms only; the
    /// object system (COOL) is not part of clipsx yet.
    Cool(CoolConstruct),
    /// clipsx's `(require LIBRARY+)`: libraries shipped with clipsx, loaded in place.
    Require(Vec<Name>),
}

impl ConstructKind {
    /// The construct's keyword, e.g. `"defrule"`.
    pub fn keyword(&self) -> &str {
        match self {
            ConstructKind::Deftemplate(_) => "deftemplate",
            ConstructKind::Deffacts(_) => "deffacts",
            ConstructKind::Defrule(_) => "defrule",
            ConstructKind::Defglobal(_) => "defglobal",
            ConstructKind::Deffunction(_) => "deffunction",
            ConstructKind::Defmodule(_) => "defmodule",
            ConstructKind::Defgeneric(_) => "defgeneric",
            ConstructKind::Defmethod(_) => "defmethod",
            ConstructKind::Cool(c) => c.keyword.as_str(),
            ConstructKind::Require(_) => "require",
        }
    }
}

/// A construct name, possibly module-qualified (`MOD::name`).
#[derive(Clone, Debug, PartialEq)]
pub struct QualifiedName {
    pub module: Option<String>,
    pub name: String,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Deftemplate {
    pub name: QualifiedName,
    pub comment: Option<String>,
    pub slots: Vec<SlotDef>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SlotDef {
    pub multi: bool,
    pub name: Name,
    pub attributes: Vec<SlotAttribute>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SlotAttribute {
    pub kind: SlotAttributeKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum SlotAttributeKind {
    /// `(type T+)`, or `(type ?VARIABLE)` (an empty list).
    Type(Vec<Name>),
    /// `(allowed-symbols ...)` and friends; `values` is `None` for `?VARIABLE`.
    Allowed {
        kind: AllowedKind,
        values: Option<Vec<Literal>>,
    },
    /// `(range <lo> <hi>)`; `None` bounds are `?VARIABLE`.
    Range {
        low: Option<Literal>,
        high: Option<Literal>,
    },
    /// `(cardinality <lo> <hi>)`; `None` bounds are `?VARIABLE`.
    Cardinality {
        low: Option<i64>,
        high: Option<i64>,
    },
    Default(DefaultValue),
    /// `(default-dynamic <expr>*)`.
    DefaultDynamic(Vec<Expr>),
    /// `(facet <name> <constant>)` or `(multifacet <name> <constant>*)` (COOL facets).
    Facet {
        multi: bool,
        name: Name,
        values: Vec<Literal>,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AllowedKind {
    Symbols,
    Strings,
    Lexemes,
    Integers,
    Floats,
    Numbers,
    InstanceNames,
    Classes,
    Values,
}

impl AllowedKind {
    pub fn clips_name(self) -> &'static str {
        match self {
            AllowedKind::Symbols => "allowed-symbols",
            AllowedKind::Strings => "allowed-strings",
            AllowedKind::Lexemes => "allowed-lexemes",
            AllowedKind::Integers => "allowed-integers",
            AllowedKind::Floats => "allowed-floats",
            AllowedKind::Numbers => "allowed-numbers",
            AllowedKind::InstanceNames => "allowed-instance-names",
            AllowedKind::Classes => "allowed-classes",
            AllowedKind::Values => "allowed-values",
        }
    }

    pub fn from_name(name: &str) -> Option<AllowedKind> {
        use AllowedKind::*;
        [
            Symbols,
            Strings,
            Lexemes,
            Integers,
            Floats,
            Numbers,
            InstanceNames,
            Classes,
            Values,
        ]
        .into_iter()
        .find(|k| k.clips_name() == name)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum DefaultValue {
    /// `(default ?NONE)`: the slot must be given a value.
    None,
    /// `(default ?DERIVE)`: a value derived from the constraints.
    Derive,
    Exprs(Vec<Expr>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Deffacts {
    pub name: QualifiedName,
    pub comment: Option<String>,
    /// Each fact is kept as a call-shaped form: `(relation field*)` (see [`super::expr::Call`]).
    pub facts: Vec<Expr>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Defrule {
    pub name: QualifiedName,
    pub comment: Option<String>,
    pub salience: Option<Expr>,
    pub auto_focus: Option<bool>,
    pub conditions: Vec<CondElem>,
    /// The `=>` token.
    pub arrow: Span,
    pub actions: Vec<Expr>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Defglobal {
    /// `(defglobal MOD ?*x* = 1)`: the module the globals go into.
    pub module: Option<Name>,
    pub globals: Vec<GlobalDef>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct GlobalDef {
    pub name: Name,
    pub value: Expr,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Deffunction {
    pub name: QualifiedName,
    pub comment: Option<String>,
    pub params: Vec<Name>,
    /// The `$?rest` parameter, if any.
    pub rest: Option<Name>,
    pub body: Vec<Expr>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Defmodule {
    pub name: Name,
    pub comment: Option<String>,
    pub ports: Vec<PortSpec>,
}

/// `(export ...)` or `(import MODULE ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct PortSpec {
    /// `None` for export, the source module for import.
    pub import_from: Option<Name>,
    /// `deftemplate`, `defglobal`, ... or `None` for "every construct type".
    pub construct: Option<Name>,
    pub items: PortItems,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum PortItems {
    /// `?ALL`
    All,
    /// `?NONE`
    None,
    Names(Vec<Name>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Defgeneric {
    pub name: QualifiedName,
    pub comment: Option<String>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Defmethod {
    pub name: QualifiedName,
    pub index: Option<i64>,
    pub comment: Option<String>,
    pub params: Vec<MethodParam>,
    pub rest: Option<MethodParam>,
    pub body: Vec<Expr>,
}

/// `?x`, or `(?x TYPE* [query])`.
#[derive(Clone, Debug, PartialEq)]
pub struct MethodParam {
    pub name: Name,
    pub types: Vec<Name>,
    pub query: Option<Expr>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct CoolConstruct {
    pub keyword: String,
    pub name: Option<Name>,
}
