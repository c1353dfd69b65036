//! Complete matches become activations: the basis CLIPS prints for them, their logical
//! support, and the bookkeeping when one fires.

use super::*;
use crate::agenda::{Activation, Strategy};

impl Environment {
    /// A complete match of rule disjunct `net`: an activation on the agenda.
    pub(super) fn activate(&mut self, net: NetId, token: TokenId) {
        let fact_timetags = if Agenda::needs_fact_timetags(self.matcher.agenda.strategy()) {
            self.basis(token).1
        } else {
            Vec::new()
        };
        let salience = self.activation_salience(net);
        let n = &self.matcher.nets[net.index()];
        let new = crate::agenda::NewActivation {
            net,
            token,
            rule: Arc::clone(&n.rule),
            module: n.module,
            salience,
            fact_timetags,
            complexity: n.complexity,
            random_id: self.rand.next(),
        };
        let module = new.module;
        let id = self.matcher.agenda.add(new);
        self.matcher.token_mut(token).activations.push(id);
        if self.watch.activations {
            if let Some(activation) = self.matcher.agenda.get(id) {
                let line = format!("==> Activation {}\n", self.activation_line(activation));
                self.write("wtrace", &line);
            }
        }
        if self.matcher.nets[net.index()].auto_focus {
            self.focus(module);
        }
    }

    /// The partial match of `net`'s logical CEs within `token` (the support of what its
    /// firing asserts), or `None` if the rule has no logical CEs.
    pub(crate) fn logical_support(&self, net: NetId, token: TokenId) -> Option<TokenId> {
        let depth = self.matcher.nets[net.index()].logical;
        if depth == 0 {
            return None;
        }
        let mut chain = Vec::new();
        let mut current = Some(token);
        while let Some(id) = current {
            chain.push(id);
            current = self.matcher.token(id).parent;
        }
        chain.reverse();
        // chain[0] is the root; chain[depth] has passed the last logical join.
        chain.get(depth).copied()
    }

    /// `0      rule: f-1,f-2`, as `(agenda)` and the activation trace print an activation.
    pub fn activation_line(&self, a: &Activation) -> String {
        format!(
            "{:<7}{}: {}",
            a.salience,
            a.rule_name(),
            self.activation_basis_text(a)
        )
    }

    /// `f-1,f-2,*`, as CLIPS lists the facts of an activation (read from its token, which
    /// lives as long as the activation, and while the activation is taken away).
    pub fn activation_basis_text(&self, a: &Activation) -> String {
        crate::agenda::basis_text(&self.basis(a.token).0)
    }

    /// Changes the conflict-resolution strategy and re-sorts the agenda; LEX and MEA read
    /// the time tags of each activation's facts.
    pub fn set_strategy(&mut self, strategy: Strategy) {
        let mut agenda = std::mem::take(&mut self.matcher.agenda);
        agenda.set_strategy(strategy, |a| self.basis(a.token).1);
        self.matcher.agenda = agenda;
    }

    /// An activation left the agenda to fire; its token no longer refers to it.
    pub(crate) fn fired(&mut self, token: TokenId, activation: ActivationId) {
        if let Some(t) = self.matcher.tokens.get_mut(token.0) {
            t.activations.retain(|a| *a != activation);
        }
    }

    /// The facts of a match in CE order (their indices; 0 for the `*` of not, exists, negated
    /// conjunctions and a leading test), with the facts' time tags (0 for `*`).
    pub(super) fn basis(&self, token: TokenId) -> (Vec<u64>, Vec<u64>) {
        let mut parts = Vec::with_capacity(8);
        let mut tags = Vec::with_capacity(8);
        let mut current = Some(token);
        while let Some(id) = current {
            let t = self.matcher.token(id);
            if let Some(j) = t.join {
                let join = &self.matcher.joins[j.index()];
                match (&*join.kind, t.matched) {
                    (JoinKind::Positive(_), Some(m)) => {
                        let record = self.matcher.alpha_match(m);
                        parts.push(record.fact.0);
                        tags.push(record.source.timetag);
                    }
                    (JoinKind::Not(_) | JoinKind::Exists(_) | JoinKind::NotAll { .. }, _) => {
                        parts.push(0);
                        tags.push(0);
                    }
                    (JoinKind::Test(_), _) if join.parent.is_none() || join.opens_group => {
                        parts.push(0);
                        tags.push(0);
                    }
                    _ => {}
                }
            }
            current = t.parent;
        }
        if parts.is_empty() {
            return (vec![0], vec![0]);
        }
        parts.reverse();
        tags.reverse();
        (parts, tags)
    }
}
