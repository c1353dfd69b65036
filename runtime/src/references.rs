//! Which constructs call a deffunction or generic function: CLIPS refuses to delete one
//! that other constructs use (`[PRNTUTIL4] Unable to delete ...`). A call counts when its
//! written name is the procedure's bare name or its `MODULE::name` key; calls the reader
//! bound to a builtin do not count.

use crate::env::Environment;
use crate::modules::bare_name;
use clipsx_lang::ast::{CondElem, CondElemKind, Expr, ExprKind, PatternItem, TermKind};
use clipsx_lang::parser::visit;

/// What is looked for: calls of one procedure, except from one construct (its own body).
struct Target<'a> {
    key: &'a str,
    bare: &'a str,
}

impl Target<'_> {
    fn called_in(&self, exprs: &[Expr]) -> bool {
        let mut found = false;
        for e in exprs {
            visit(e, &mut |e| {
                if let ExprKind::Call(c) = &e.kind {
                    let name = c.name.text.as_str();
                    found |= !c.builtin && (name == self.bare || name == self.key);
                }
            });
            if found {
                return true;
            }
        }
        false
    }

    fn called_in_conditions(&self, ces: &[CondElem]) -> bool {
        ces.iter().any(|ce| match &ce.kind {
            CondElemKind::Test(e) => self.called_in(std::slice::from_ref(e)),
            CondElemKind::Not(inner) => self.called_in_conditions(std::slice::from_ref(inner)),
            CondElemKind::And(list)
            | CondElemKind::Or(list)
            | CondElemKind::Exists(list)
            | CondElemKind::Forall(list)
            | CondElemKind::Logical(list) => self.called_in_conditions(list),
            CondElemKind::Pattern(p) => p.items.iter().any(|item| {
                let constraints = match item {
                    PatternItem::Field(c) => std::slice::from_ref(c),
                    PatternItem::Slot(s) => s.constraints.as_slice(),
                };
                constraints
                    .iter()
                    .flat_map(|c| c.alternatives.iter().flatten())
                    .any(|t| match &t.kind {
                        TermKind::Predicate(e) | TermKind::ReturnValue(e) => {
                            self.called_in(std::slice::from_ref(e))
                        }
                        _ => false,
                    })
            }),
        })
    }
}

impl Environment {
    /// Whether a construct other than the procedure `key` itself (a deffunction or generic
    /// function) calls it: a deffunction, a rule, or another generic's method.
    pub fn procedure_referenced(&self, key: &str) -> bool {
        let target = Target {
            key,
            bare: bare_name(key),
        };
        let in_deffunctions = self
            .deffunctions
            .iter()
            .filter(|d| d.name != key)
            .any(|d| target.called_in(&d.def.body));
        let in_rules = self.rules.iter().any(|r| {
            target.called_in(&r.def.actions)
                || target.called_in(r.def.salience.as_slice())
                || target.called_in_conditions(&r.def.conditions)
        });
        let in_methods = self
            .methods
            .iter()
            .filter(|(k, _)| k.as_str() != key)
            .flat_map(|(_, m)| m.list.iter())
            .any(|m| {
                let queries: Vec<Expr> = m
                    .restrictions
                    .iter()
                    .filter_map(|r| match &r.query {
                        Some(crate::generic::Query::Expr { expr, .. }) => Some(expr.clone()),
                        _ => None,
                    })
                    .collect();
                target.called_in(&m.body) || target.called_in(&queries)
            });
        in_deffunctions || in_rules || in_methods
    }
}
