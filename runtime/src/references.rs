//! Construct lookups for the undef* commands (deffacts, defglobals), and which constructs
//! call a deffunction or generic function: CLIPS refuses to delete one
//! that other constructs use (`[PRNTUTIL4] Unable to delete ...`). A call counts when its
//! written name is the procedure's bare name or its `MODULE::name` key; calls the reader
//! bound to a builtin do not count.

use crate::env::Environment;
use crate::modules::bare_name;
use clipsx_lang::ast::{BindTarget, CondElem, CondElemKind, Expr, ExprKind, PatternItem, TermKind};
use clipsx_lang::parser::visit;

/// What is looked for: calls of one procedure, or uses of one global.
struct Target<'a> {
    key: &'a str,
    bare: &'a str,
    global: bool,
}

impl Target<'_> {
    fn found_in(&self, e: &Expr) -> bool {
        match &e.kind {
            ExprKind::Call(c) if !self.global => {
                let name = c.name.text.as_str();
                !c.builtin && (name == self.bare || name == self.key)
            }
            ExprKind::Global(name) | ExprKind::MultiGlobal(name) if self.global => {
                name == self.bare
            }
            ExprKind::Bind(b) if self.global => {
                matches!(&b.target, BindTarget::Global(name) if name.text == self.bare)
            }
            _ => false,
        }
    }

    fn called_in(&self, exprs: &[Expr]) -> bool {
        let mut found = false;
        for e in exprs {
            visit(e, &mut |e| found |= self.found_in(e));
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
    /// The key of the deffacts `written` names in the current module (deffacts are not
    /// exported, so only the current module's or a `MODULE::name`).
    pub fn deffacts_key(&self, written: &str) -> Option<String> {
        let (module, name) = self.modules.split(written)?;
        let key = self.modules.key(module, name).into_owned();
        self.deffacts.get(&key).is_some().then_some(key)
    }

    /// `(undeffacts name)`: false if there is none.
    pub fn undefine_deffacts(&mut self, written: &str) -> bool {
        match self.deffacts_key(written) {
            Some(key) => self.deffacts.remove(&key),
            None => false,
        }
    }

    /// `(undefglobal name)`: `None` if the current module sees none, `Some(false)` if other
    /// constructs use it.
    pub fn undefine_global(&mut self, written: &str) -> Option<bool> {
        let exists = |k: &str| self.globals.get(k).is_some();
        let key = self
            .modules
            .resolve(crate::modules::Portable::Defglobal, written, &exists)
            .map(|k| k.into_owned());
        let key = key?;
        if self.global_referenced(&key) {
            return Some(false);
        }
        Some(self.globals.remove(&key))
    }

    /// Whether a construct other than the procedure `key` itself (a deffunction or generic
    /// function) calls it: a deffunction, a rule, or another generic's method.
    pub fn procedure_referenced(&self, key: &str) -> bool {
        let target = Target {
            key,
            bare: bare_name(key),
            global: false,
        };
        self.referenced_by_others(&target)
    }

    /// Whether a deffunction, rule, method or other defglobal uses the global `key`.
    pub fn global_referenced(&self, key: &str) -> bool {
        let target = Target {
            key,
            bare: bare_name(key),
            global: true,
        };
        let in_globals = self
            .globals
            .iter()
            .filter(|g| g.name != key)
            .any(|g| target.called_in(std::slice::from_ref(&g.initial)));
        in_globals || self.referenced_by_others(&target)
    }

    fn referenced_by_others(&self, target: &Target) -> bool {
        let key = target.key;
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
        // Deffacts count for procedures only: CLIPS lets one lose a global it uses.
        let in_deffacts =
            !target.global && self.deffacts.iter().any(|d| target.called_in(&d.def.facts));
        in_deffunctions || in_rules || in_methods || in_deffacts
    }
}
