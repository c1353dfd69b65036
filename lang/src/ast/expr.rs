//! Expressions: constants, variables, function calls and the special forms whose arguments are
//! not plain expressions (`if`, `while`, `loop-for-count`, `switch`, `progn$`/`foreach`, `bind`
//! and the fact-set and instance-set query functions).

use crate::source::Span;

/// A name as written, with where it was written. Two names are equal when their texts are,
/// wherever they were written.
#[derive(Clone, Debug)]
pub struct Name {
    pub text: String,
    pub span: Span,
}

impl PartialEq for Name {
    fn eq(&self, other: &Name) -> bool {
        self.text == other.text
    }
}

/// A constant as CLIPS reads it. SYMBOL, STRING and INSTANCE-NAME stay distinct.
#[derive(Clone, Debug, PartialEq)]
/// Text is shared ([`Text`]): evaluating a literal hands out the same text every time
/// instead of copying it, and equal values then compare by pointer first.
pub enum Literal {
    Symbol(Text),
    /// The string's contents, escapes already decoded.
    String(Text),
    Integer(i64),
    Float(f64),
    /// The instance name without its brackets.
    InstanceName(Text),
}

/// Shared, immutable text: one pointer wide (its length lives with the text), so that a
/// value holding it is two words, not three.
pub type Text = arcstr::ArcStr;

/// An expression and where it was read. Equality and the `Debug` form are the code's alone,
/// not where it stands: the matcher shares the tests of two rules when they are the same
/// code, as CLIPS does, and keys its pattern nodes by their `Debug` form.
#[derive(Clone)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

impl PartialEq for Expr {
    fn eq(&self, other: &Expr) -> bool {
        self.kind == other.kind
    }
}

impl std::fmt::Debug for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.kind.fmt(f)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    Literal(Literal),
    /// `?x`; the name is stored without the `?`.
    Variable(String),
    /// `$?x`.
    MultiVariable(String),
    /// `?*x*`; the name is stored without `?*` and `*`.
    Global(String),
    /// `$?*x*`.
    MultiGlobal(String),
    Call(Call),
    If(Box<If>),
    While(Box<While>),
    LoopForCount(Box<LoopForCount>),
    Switch(Box<Switch>),
    /// `(progn$ ...)` and `(foreach ...)`.
    Foreach(Box<Foreach>),
    Bind(Box<Bind>),
    /// `(do-for-fact ...)` and the other fact-set and instance-set queries.
    Query(Box<Query>),
}

/// `(name arg*)`. For `assert`, `modify` and the like, the arguments are kept as calls too:
/// whether `(slot 1)` is a slot or a nested call depends on the templates, which the compiler
/// knows and the reader does not.
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    pub name: Name,
    pub args: Vec<Expr>,
    /// The reader bound the call to the builtin of that name: no deffunction or generic
    /// function had the name then, and as in CLIPS one defined later does not take over.
    pub builtin: bool,
    /// Where the evaluator remembers which builtin the name resolved to (the reader leaves
    /// it empty; see [`ResolveCache`]).
    pub resolved: ResolveCache,
    /// What [`Call::new`] found in the name and the arguments, so that the evaluator does
    /// not compare names on every call. Private: a call is only made by `new`.
    shape: CallShape,
}

/// Whether a call is a sequence expansion, and whether it has one among its arguments.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
struct CallShape {
    expansion: bool,
    expands: bool,
}

/// A word the evaluator may fill with what a name resolved to, so a call evaluated again
/// skips the lookup. The reader never reads it, and it takes no part in comparing or
/// printing trees: it is a cache, not syntax. Whoever fills it must make every value
/// self-validating (the runtime packs the identity of its function registry with the
/// function's index), since one tree may be evaluated by several environments and threads.
#[derive(Default)]
pub struct ResolveCache(std::sync::atomic::AtomicU64);

impl ResolveCache {
    /// 0 when nothing was stored.
    pub fn get(&self) -> u64 {
        self.0.load(std::sync::atomic::Ordering::Relaxed)
    }

    pub fn set(&self, value: u64) {
        self.0.store(value, std::sync::atomic::Ordering::Relaxed)
    }
}

impl Clone for ResolveCache {
    fn clone(&self) -> Self {
        ResolveCache(std::sync::atomic::AtomicU64::new(self.get()))
    }
}

impl PartialEq for ResolveCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for ResolveCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ResolveCache")
    }
}

/// The name of the call the reader wraps a `$?x` argument in while sequence-operator
/// recognition is on: its one argument's fields are spliced into the enclosing call's
/// arguments (CLIPS's hidden `expand$`). No source text can name it.
pub const SEQUENCE_EXPANSION: &str = "(expand$)";

impl Call {
    /// The call of `name` with `args`; `builtin` as in [`Call::builtin`].
    pub fn new(name: Name, args: Vec<Expr>, builtin: bool) -> Call {
        let expansion = name.text == SEQUENCE_EXPANSION || name.text == "expand$";
        let expands = args
            .iter()
            .any(|a| matches!(&a.kind, ExprKind::Call(c) if c.is_expansion()));
        Call {
            name,
            args,
            builtin,
            resolved: ResolveCache::default(),
            shape: CallShape { expansion, expands },
        }
    }

    /// Whether some argument is a sequence expansion (its count is known only at run time).
    #[inline]
    pub fn expands(&self) -> bool {
        self.shape.expands
    }

    /// Whether this call is a sequence expansion: the reader's hidden one or a written
    /// `(expand$ ...)`.
    #[inline]
    pub fn is_expansion(&self) -> bool {
        self.shape.expansion
    }

    /// Whether this call is the reader's hidden sequence expansion (not a written
    /// `(expand$ ...)`).
    #[inline]
    pub fn is_hidden_expansion(&self) -> bool {
        self.shape.expansion && self.name.text.len() == SEQUENCE_EXPANSION.len()
    }
}

/// Whether `args[i]` is the `=` of a `=(f ...)` slot value in `modify` or `duplicate`: a mark
/// before the call, not a value of its own.
pub fn is_value_call_mark(args: &[Expr], i: usize) -> bool {
    matches!(&args[i].kind, ExprKind::Literal(Literal::Symbol(s)) if &**s == "=")
        && args
            .get(i + 1)
            .is_some_and(|next| matches!(next.kind, ExprKind::Call(_)))
}

#[derive(Clone, Debug, PartialEq)]
pub struct If {
    pub condition: Expr,
    pub then_actions: Vec<Expr>,
    /// `None` when there is no `else`.
    pub else_actions: Option<Vec<Expr>>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct While {
    pub condition: Expr,
    pub body: Vec<Expr>,
}

/// `(loop-for-count <end> ...)`, `(loop-for-count (?i <end>) ...)` or
/// `(loop-for-count (?i <start> <end>) ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopForCount {
    pub variable: Option<Name>,
    /// `None` means the default start, 1.
    pub start: Option<Expr>,
    pub end: Expr,
    pub body: Vec<Expr>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Switch {
    pub subject: Expr,
    pub cases: Vec<SwitchCase>,
    pub default: Option<Vec<Expr>>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SwitchCase {
    pub value: Expr,
    pub actions: Vec<Expr>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ForeachForm {
    /// `(progn$ (?x <expr>*) ...)` or `(progn$ <expr> ...)`.
    Progn,
    /// `(foreach ?x <expr>* ...)`.
    Foreach,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Foreach {
    pub form: ForeachForm,
    /// The loop variable; `progn$` may omit it.
    pub variable: Option<Name>,
    pub list: Expr,
    pub body: Vec<Expr>,
}

/// `(bind ?x <expr>*)` or `(bind ?*g* <expr>*)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Bind {
    pub target: BindTarget,
    pub values: Vec<Expr>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum BindTarget {
    Local(Name),
    Global(Name),
}

/// The query functions, each with its CLIPS name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum QueryKind {
    AnyFact,
    FindFact,
    FindAllFacts,
    DoForFact,
    DoForAllFacts,
    DelayedDoForAllFacts,
    AnyInstance,
    FindInstance,
    FindAllInstances,
    DoForInstance,
    DoForAllInstances,
    DelayedDoForAllInstances,
}

impl QueryKind {
    pub const ALL: [QueryKind; 12] = [
        QueryKind::AnyFact,
        QueryKind::FindFact,
        QueryKind::FindAllFacts,
        QueryKind::DoForFact,
        QueryKind::DoForAllFacts,
        QueryKind::DelayedDoForAllFacts,
        QueryKind::AnyInstance,
        QueryKind::FindInstance,
        QueryKind::FindAllInstances,
        QueryKind::DoForInstance,
        QueryKind::DoForAllInstances,
        QueryKind::DelayedDoForAllInstances,
    ];

    pub fn clips_name(self) -> &'static str {
        match self {
            QueryKind::AnyFact => "any-factp",
            QueryKind::FindFact => "find-fact",
            QueryKind::FindAllFacts => "find-all-facts",
            QueryKind::DoForFact => "do-for-fact",
            QueryKind::DoForAllFacts => "do-for-all-facts",
            QueryKind::DelayedDoForAllFacts => "delayed-do-for-all-facts",
            QueryKind::AnyInstance => "any-instancep",
            QueryKind::FindInstance => "find-instance",
            QueryKind::FindAllInstances => "find-all-instances",
            QueryKind::DoForInstance => "do-for-instance",
            QueryKind::DoForAllInstances => "do-for-all-instances",
            QueryKind::DelayedDoForAllInstances => "delayed-do-for-all-instances",
        }
    }

    pub fn from_name(name: &str) -> Option<QueryKind> {
        QueryKind::ALL.into_iter().find(|k| k.clips_name() == name)
    }

    /// True for the forms that take actions after the query.
    pub fn has_actions(self) -> bool {
        matches!(
            self,
            QueryKind::DoForFact
                | QueryKind::DoForAllFacts
                | QueryKind::DelayedDoForAllFacts
                | QueryKind::DoForInstance
                | QueryKind::DoForAllInstances
                | QueryKind::DelayedDoForAllInstances
        )
    }
}

/// `(do-for-fact ((?f t1 t2) (?g t3)) <query> <action>*)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    pub kind: QueryKind,
    pub templates: Vec<QueryTemplate>,
    pub query: Expr,
    pub actions: Vec<Expr>,
}

/// `(?f t1 t2)`: a member variable and the templates (or classes) it ranges over.
#[derive(Clone, Debug, PartialEq)]
pub struct QueryTemplate {
    pub variable: Name,
    /// Template names; a template may also be given by an expression, as CLIPS allows.
    pub templates: Vec<Expr>,
    pub span: Span,
}
