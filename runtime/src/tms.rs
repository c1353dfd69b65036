//! Truth maintenance: facts asserted by a rule with `logical` CEs depend on the partial match
//! of those CEs, and are retracted when their last support goes away. A fact asserted
//! without logical support is unconditional and stays.

use crate::env::Environment;
use crate::facts::FactId;
use crate::rete::TokenId;
use crate::spare::ReleaseSpare;
use rustc_hash::FxHashMap;
use std::collections::VecDeque;

#[derive(Default)]
pub struct Tms {
    /// The partial matches supporting each logically asserted fact.
    supports: FxHashMap<FactId, Vec<TokenId>>,
    /// The facts each partial match supports.
    supported: FxHashMap<TokenId, Vec<FactId>>,
    /// Facts that lost their last support, retracted when the current change is done.
    pending: VecDeque<FactId>,
    /// The logical support of the rule firing now, if its rule has logical CEs.
    pub(crate) current: Option<TokenId>,
    flushing: bool,
}

impl Tms {
    pub fn clear(&mut self) {
        *self = Tms::default();
    }
}

impl Environment {
    /// Records that `fact` was just asserted (`new`: it did not exist before).
    pub(crate) fn tms_asserted(&mut self, fact: FactId, new: bool) {
        match self.tms.current {
            Some(token) => {
                // Support is added to a new fact or one that already has logical support; a
                // fact that exists unconditionally stays so.
                if new || self.tms.supports.contains_key(&fact) {
                    let list = self.tms.supports.entry(fact).or_default();
                    if !list.contains(&token) {
                        list.push(token);
                        self.tms.supported.entry(token).or_default().push(fact);
                    }
                }
            }
            None => {
                // An unconditional assert makes the fact unconditional.
                if let Some(tokens) = self.tms.supports.remove(&fact) {
                    for t in tokens {
                        if let Some(facts) = self.tms.supported.get_mut(&t) {
                            facts.retain(|f| *f != fact);
                        }
                    }
                }
            }
        }
    }

    /// A retracted fact needs no support any more.
    pub(crate) fn tms_retracted(&mut self, fact: FactId) {
        if let Some(tokens) = self.tms.supports.remove(&fact) {
            self.tms.supports.release_spare();
            for t in tokens {
                if let Some(facts) = self.tms.supported.get_mut(&t) {
                    facts.retain(|f| *f != fact);
                }
            }
        }
    }

    /// A partial match went away: the facts it supported lose that support.
    pub(crate) fn tms_token_removed(&mut self, token: TokenId) {
        let Some(facts) = self.tms.supported.remove(&token) else {
            return;
        };
        self.tms.supported.release_spare();
        for fact in facts {
            if let Some(list) = self.tms.supports.get_mut(&fact) {
                list.retain(|t| *t != token);
                if list.is_empty() {
                    self.tms.supports.remove(&fact);
                    self.tms.pending.push_back(fact);
                }
            }
        }
    }

    /// Retracts the facts left without support (which may take more support away).
    pub(crate) fn tms_flush(&mut self) {
        if self.tms.flushing {
            return;
        }
        self.tms.flushing = true;
        while let Some(fact) = self.tms.pending.pop_front() {
            self.retract_fact(fact);
        }
        self.tms.flushing = false;
    }
}
