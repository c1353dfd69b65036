//! Variable scoping checks CLIPS makes once a construct has been read: every variable an
//! action uses must be a parameter, bound on the rule's left-hand side, or the target of a
//! `bind` somewhere in the construct; loop and query variables exist only inside their form.

use super::ParseEnv;
use crate::ast::*;
use crate::diagnostic::{Diagnostic, ErrorId};
use crate::source::Span;
use rustc_hash::FxHashSet as HashSet;

/// The first variable of `body` that nothing defines, with where it is used.
pub(super) fn undefined_variable(body: &[Expr], known: &HashSet<String>) -> Option<(String, Span)> {
    let mut known = known.clone();
    for e in body {
        super::special::visit(e, &mut |e| {
            if let ExprKind::Bind(b) = &e.kind {
                if let BindTarget::Local(v) = &b.target {
                    known.insert(v.text.clone());
                }
            }
        });
    }
    let mut scopes: Vec<String> = Vec::new();
    body.iter()
        .find_map(|e| first_undefined(e, &known, &mut scopes))
}

fn first_undefined(
    e: &Expr,
    known: &HashSet<String>,
    scopes: &mut Vec<String>,
) -> Option<(String, Span)> {
    stacker::maybe_grow(64 * 1024, 1024 * 1024, || {
        first_undefined_here(e, known, scopes)
    })
}

fn first_undefined_here(
    e: &Expr,
    known: &HashSet<String>,
    scopes: &mut Vec<String>,
) -> Option<(String, Span)> {
    let all = |list: &[Expr], scopes: &mut Vec<String>| {
        list.iter().find_map(|x| first_undefined(x, known, scopes))
    };
    match &e.kind {
        ExprKind::Variable(name) | ExprKind::MultiVariable(name) => {
            let base = name.split_once(':').map_or(name.as_str(), |(b, _)| b);
            let defined =
                known.contains(name.as_str()) || scopes.iter().any(|s| s == name || s == base);
            (!defined).then(|| (name.clone(), e.span))
        }
        ExprKind::Literal(_) | ExprKind::Global(_) | ExprKind::MultiGlobal(_) => None,
        ExprKind::Call(c) => all(&c.args, scopes),
        ExprKind::If(i) => first_undefined(&i.condition, known, scopes)
            .or_else(|| all(&i.then_actions, scopes))
            .or_else(|| i.else_actions.as_deref().and_then(|a| all(a, scopes))),
        ExprKind::While(w) => {
            first_undefined(&w.condition, known, scopes).or_else(|| all(&w.body, scopes))
        }
        ExprKind::LoopForCount(l) => {
            let head = l
                .start
                .as_ref()
                .and_then(|s| first_undefined(s, known, scopes))
                .or_else(|| first_undefined(&l.end, known, scopes));
            head.or_else(|| {
                with_scope(
                    scopes,
                    l.variable.iter().map(|v| v.text.clone()).collect(),
                    |s| all(&l.body, s),
                )
            })
        }
        ExprKind::Switch(s) => first_undefined(&s.subject, known, scopes)
            .or_else(|| {
                s.cases.iter().find_map(|c| {
                    first_undefined(&c.value, known, scopes).or_else(|| all(&c.actions, scopes))
                })
            })
            .or_else(|| s.default.as_deref().and_then(|d| all(d, scopes))),
        ExprKind::Foreach(f) => first_undefined(&f.list, known, scopes).or_else(|| {
            let names = f
                .variable
                .iter()
                .flat_map(|v| [v.text.clone(), format!("{}-index", v.text)])
                .collect();
            with_scope(scopes, names, |s| all(&f.body, s))
        }),
        ExprKind::Bind(b) => all(&b.values, scopes),
        ExprKind::Query(q) => {
            let names = q
                .templates
                .iter()
                .map(|t| t.variable.text.clone())
                .collect();
            with_scope(scopes, names, |s| {
                first_undefined(&q.query, known, s).or_else(|| all(&q.actions, s))
            })
        }
    }
}

fn with_scope<T>(
    scopes: &mut Vec<String>,
    names: Vec<String>,
    f: impl FnOnce(&mut Vec<String>) -> T,
) -> T {
    let depth = scopes.len();
    scopes.extend(names);
    let result = f(scopes);
    scopes.truncate(depth);
    result
}

/// `[PRCCODE3]` for a variable no one defines; `what` completes "referenced in ...".
pub(super) fn undefined_variable_error(name: &str, span: Span, what: &str) -> Diagnostic {
    Diagnostic::error(
        Some(ErrorId::new("PRCCODE", 3)),
        format!("Undefined variable ?{name} referenced in {what}."),
        span,
    )
    .with_label("not a parameter, not bound on the left-hand side, and never bound with `bind`")
}

/// The variables a rule's left-hand side binds for its actions: those of patterns outside
/// `not`, `exists` and `forall`, and fact-address variables.
pub(super) fn lhs_bindings(ces: &[CondElem], out: &mut HashSet<String>) {
    for ce in ces {
        match &ce.kind {
            CondElemKind::Pattern(p) => {
                if let Some(b) = &p.binding {
                    out.insert(b.text.clone());
                }
                for term in p.terms() {
                    if let (false, TermKind::Variable(v) | TermKind::MultiVariable(v)) =
                        (term.negated, &term.kind)
                    {
                        out.insert(v.clone());
                    }
                }
            }
            CondElemKind::And(list) | CondElemKind::Or(list) | CondElemKind::Logical(list) => {
                lhs_bindings(list, out)
            }
            CondElemKind::Not(_)
            | CondElemKind::Exists(_)
            | CondElemKind::Forall(_)
            | CondElemKind::Test(_) => {}
        }
    }
}

/// `[GLOBLPSR1]` for the first global variable in `exprs` that the environment lacks.
/// The checks CLIPS makes on a body of actions once it is read: every local variable is
/// known (`known`, or bound by `bind` before its use), every global is defined. `what` names
/// the body in the error (`RHS of defrule`, `deffunction`).
pub(super) fn check_actions(
    exprs: &[Expr],
    known: &HashSet<String>,
    what: &str,
    env: &dyn ParseEnv,
) -> Result<(), Diagnostic> {
    if let Some((var, span)) = undefined_variable(exprs, known) {
        return Err(undefined_variable_error(&var, span, what));
    }
    match undefined_global(exprs, env) {
        Some(diag) => Err(diag),
        None => Ok(()),
    }
}

pub(super) fn undefined_global(exprs: &[Expr], env: &dyn ParseEnv) -> Option<Diagnostic> {
    let mut found = None;
    for e in exprs {
        super::special::visit(e, &mut |e| {
            if let ExprKind::Global(name) | ExprKind::MultiGlobal(name) = &e.kind {
                if found.is_none() && !env.global_exists(name) {
                    found = Some((name.clone(), e.span));
                }
            }
            if let ExprKind::Bind(b) = &e.kind {
                if let BindTarget::Global(name) = &b.target {
                    if found.is_none() && !env.global_exists(&name.text) {
                        found = Some((name.text.clone(), name.span));
                    }
                }
            }
        });
    }
    found.map(|(name, span)| {
        Diagnostic::error(
            Some(ErrorId::new("GLOBLPSR", 1)),
            format!("\nGlobal variable ?*{name}* was referenced, but is not defined."),
            span,
        )
        .with_label("no defglobal defines this variable")
    })
}
