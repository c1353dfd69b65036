//! The agenda: activations ordered by salience, then by the conflict-resolution strategy.

use crate::rete::{NetId, TokenId};
use std::collections::{BTreeMap, HashMap};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ActivationId(pub u64);

/// CLIPS's conflict-resolution strategies (those implemented so far).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Strategy {
    /// Newest activation first among equal salience (CLIPS's default).
    #[default]
    Depth,
    /// Oldest activation first among equal salience.
    Breadth,
}

impl Strategy {
    pub fn name(self) -> &'static str {
        match self {
            Strategy::Depth => "depth",
            Strategy::Breadth => "breadth",
        }
    }

    pub fn from_name(name: &str) -> Option<Strategy> {
        match name {
            "depth" => Some(Strategy::Depth),
            "breadth" => Some(Strategy::Breadth),
            _ => None,
        }
    }
}

/// A rule instance ready to fire.
#[derive(Clone, Debug)]
pub struct Activation {
    pub id: ActivationId,
    pub net: NetId,
    pub token: TokenId,
    pub rule: std::sync::Arc<str>,
    pub salience: i64,
    /// Order of creation, the strategies' tie-breaker.
    pub timetag: u64,
    /// The facts of the match as CLIPS lists them: `f-1,f-2`, `*` for not/exists.
    pub basis: String,
}

impl Activation {
    /// `0      rule: f-1,f-2`, as `(agenda)` and the activation trace print it.
    pub fn line(&self) -> String {
        format!("{:<7}{}: {}", self.salience, self.rule, self.basis)
    }
}

type Key = (i64, i64, u64);

#[derive(Default)]
pub struct Agenda {
    strategy: Strategy,
    ordered: BTreeMap<Key, Activation>,
    keys: HashMap<ActivationId, Key>,
    next_id: u64,
    next_timetag: u64,
}

impl Agenda {
    fn key(&self, a: &Activation) -> Key {
        let order = match self.strategy {
            Strategy::Depth => -(a.timetag as i64),
            Strategy::Breadth => a.timetag as i64,
        };
        (-a.salience, order, a.id.0)
    }

    /// Adds an activation; returns it (with its id and time tag).
    pub fn add(&mut self, net: NetId, token: TokenId, rule: std::sync::Arc<str>, salience: i64, basis: String) -> Activation {
        self.next_id += 1;
        self.next_timetag += 1;
        let a = Activation { id: ActivationId(self.next_id), net, token, rule, salience, timetag: self.next_timetag, basis };
        let key = self.key(&a);
        self.keys.insert(a.id, key);
        self.ordered.insert(key, a.clone());
        a
    }

    pub fn remove(&mut self, id: ActivationId) -> Option<Activation> {
        let key = self.keys.remove(&id)?;
        self.ordered.remove(&key)
    }

    /// The activation that fires next, removed from the agenda.
    pub fn pop(&mut self) -> Option<Activation> {
        let (_, a) = self.ordered.pop_first()?;
        self.keys.remove(&a.id);
        Some(a)
    }

    pub fn iter(&self) -> impl Iterator<Item = &Activation> {
        self.ordered.values()
    }

    pub fn len(&self) -> usize {
        self.ordered.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ordered.is_empty()
    }

    pub fn strategy(&self) -> Strategy {
        self.strategy
    }

    /// Changes the strategy and re-sorts the activations already there.
    pub fn set_strategy(&mut self, strategy: Strategy) {
        self.strategy = strategy;
        let all: Vec<Activation> = std::mem::take(&mut self.ordered).into_values().collect();
        self.keys.clear();
        for a in all {
            let key = self.key(&a);
            self.keys.insert(a.id, key);
            self.ordered.insert(key, a);
        }
    }

    pub fn clear(&mut self) {
        self.ordered.clear();
        self.keys.clear();
    }
}
