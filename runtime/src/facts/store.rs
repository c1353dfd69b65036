//! The facts of an environment, in index order, with CLIPS's duplicate check.

use super::{Fact, FactId, TemplateId};
use crate::spare::ReleaseSpare;
use crate::value::Value;
use rustc_hash::FxHashMap;
use std::collections::BTreeMap;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// What `modify` did.
#[derive(Clone, Debug, PartialEq)]
pub enum Modified {
    /// The new values equal the old ones: nothing happened (CLIPS 6.4).
    Unchanged,
    /// The fact changed in place (same index, new time tag); `slots` are the changed ones.
    Changed { old: Arc<Fact>, slots: Vec<usize> },
}

/// The hash of a fact's identity for the duplicate check: its template and its values
/// (floats by their bits). Facts are found by this hash and then compared exactly, so no
/// lookup has to build a key.
fn identity(template: TemplateId, fields: &[Value]) -> u64 {
    let mut state = rustc_hash::FxHasher::default();
    template.hash(&mut state);
    for v in fields {
        v.hash_into(&mut state);
    }
    state.finish()
}

fn same_fields(a: &[Value], b: &[Value]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.same(y))
}

#[derive(Default)]
pub struct FactStore {
    facts: BTreeMap<u64, Arc<Fact>>,
    /// The facts by the hash of their identity, oldest first (several when hashes collide
    /// or with fact duplication on).
    by_key: FxHashMap<u64, Vec<u64>>,
    next_index: u64,
    next_timetag: u64,
}

impl FactStore {
    pub fn new() -> FactStore {
        FactStore {
            next_index: 1,
            next_timetag: 1,
            ..FactStore::default()
        }
    }

    pub fn get(&self, id: FactId) -> Option<&Arc<Fact>> {
        self.facts.get(&id.0)
    }

    /// Facts in index order.
    pub fn iter(&self) -> impl Iterator<Item = &Arc<Fact>> {
        self.facts.values()
    }

    pub fn len(&self) -> usize {
        self.facts.len()
    }

    pub fn is_empty(&self) -> bool {
        self.facts.is_empty()
    }

    /// The existing fact with these values, if any (the newest, as CLIPS finds it).
    pub fn find(&self, template: TemplateId, fields: &[Value]) -> Option<FactId> {
        let ids = self.by_key.get(&identity(template, fields))?;
        ids.iter()
            .rev()
            .find(|&&i| {
                self.facts
                    .get(&i)
                    .is_some_and(|f| f.template == template && same_fields(&f.fields, fields))
            })
            .map(|&i| FactId(i))
    }

    /// Adds a new fact (the caller has checked for duplicates when that matters).
    pub fn insert(&mut self, template: TemplateId, fields: Vec<Value>) -> Arc<Fact> {
        let id = FactId(self.next_index);
        self.next_index += 1;
        let fact = Arc::new(Fact {
            id,
            template,
            fields,
            timetag: self.tick(),
        });
        self.by_key
            .entry(identity(template, &fact.fields))
            .or_default()
            .push(id.0);
        self.facts.insert(id.0, Arc::clone(&fact));
        fact
    }

    fn tick(&mut self) -> u64 {
        let t = self.next_timetag;
        self.next_timetag += 1;
        t
    }

    pub fn remove(&mut self, id: FactId) -> Option<Arc<Fact>> {
        let fact = self.facts.remove(&id.0)?;
        let key = identity(fact.template, &fact.fields);
        if let Some(ids) = self.by_key.get_mut(&key) {
            ids.retain(|&i| i != id.0);
            if ids.is_empty() {
                self.by_key.remove(&key);
                self.by_key.release_spare();
            }
        }
        Some(fact)
    }

    /// Replaces a fact's values in place, keeping its index.
    pub fn modify(&mut self, id: FactId, fields: Vec<Value>) -> Option<Modified> {
        let old = Arc::clone(self.facts.get(&id.0)?);
        let slots: Vec<usize> = (0..fields.len())
            .filter(|&i| !old.fields.get(i).is_some_and(|v| v.same(&fields[i])))
            .collect();
        if slots.is_empty() {
            return Some(Modified::Unchanged);
        }
        self.remove(id);
        let fact = Arc::new(Fact {
            id,
            template: old.template,
            fields,
            timetag: self.tick(),
        });
        self.by_key
            .entry(identity(fact.template, &fact.fields))
            .or_default()
            .push(id.0);
        self.facts.insert(id.0, fact);
        Some(Modified::Changed { old, slots })
    }

    /// Removes every fact and starts the indices at 1 again (`reset`, `clear`).
    pub fn clear(&mut self) {
        self.facts.clear();
        self.by_key.clear();
        self.next_index = 1;
        self.next_timetag = 1;
    }
}
