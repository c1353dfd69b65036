//! The facts of an environment, in index order, with CLIPS's duplicate check.

use super::{Fact, FactId, TemplateId};
use crate::spare::ReleaseSpare;
use crate::value::Value;
use rustc_hash::FxHashMap;
use std::collections::BTreeSet;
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
    /// The facts by index: hashed, since the evaluator and the matcher look facts up by
    /// index far more often than facts come and go (a `?f:slot` in a query reads one per
    /// slot per fact visited).
    facts: FxHashMap<u64, Arc<Fact>>,
    /// Every fact's index, in order (what iteration follows).
    order: BTreeSet<u64>,
    /// The facts by the hash of their identity, oldest first (several when hashes collide
    /// or with fact duplication on).
    by_key: FxHashMap<u64, Vec<u64>>,
    /// The indices of each template's facts (for hosts that read one template's facts).
    by_template: FxHashMap<TemplateId, BTreeSet<u64>>,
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
        self.order.iter().map(|i| &self.facts[i])
    }

    /// The facts of one template, in index order.
    pub fn of_template(&self, template: TemplateId) -> impl Iterator<Item = &Arc<Fact>> {
        self.by_template
            .get(&template)
            .into_iter()
            .flat_map(|ids| ids.iter())
            .filter_map(|i| self.facts.get(i))
    }

    /// The indices of one template's facts, in order (no fact looked up).
    pub fn ids_of_template(&self, template: TemplateId) -> impl Iterator<Item = FactId> + '_ {
        self.by_template
            .get(&template)
            .into_iter()
            .flat_map(|ids| ids.iter().map(|&i| FactId(i)))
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
        self.by_template.entry(template).or_default().insert(id.0);
        self.facts.insert(id.0, Arc::clone(&fact));
        self.order.insert(id.0);
        fact
    }

    fn tick(&mut self) -> u64 {
        let t = self.next_timetag;
        self.next_timetag += 1;
        t
    }

    pub fn remove(&mut self, id: FactId) -> Option<Arc<Fact>> {
        let fact = self.facts.remove(&id.0)?;
        self.facts.release_spare();
        self.order.remove(&id.0);
        if let Some(ids) = self.by_template.get_mut(&fact.template) {
            ids.remove(&id.0);
        }
        self.forget_identity(&fact);
        Some(fact)
    }

    /// Takes `fact` out of the duplicate check's index.
    fn forget_identity(&mut self, fact: &Fact) {
        let key = identity(fact.template, &fact.fields);
        if let Some(ids) = self.by_key.get_mut(&key) {
            ids.retain(|&i| i != fact.id.0);
            if ids.is_empty() {
                self.by_key.remove(&key);
                self.by_key.release_spare();
            }
        }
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
        // Same index and template: only the identity index and the fact itself change.
        self.forget_identity(&old);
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

    /// Gives back the room the maps keep beyond what they hold (`release-mem`).
    pub(crate) fn shrink_to_fit(&mut self) {
        self.facts.shrink_to_fit();
        self.by_key.shrink_to_fit();
        self.by_template.shrink_to_fit();
    }

    /// Numbers the next fact 1 again (the facts are gone; time tags go on).
    pub fn restart_index(&mut self) {
        self.next_index = 1;
    }

    /// Removes every fact and starts the indices at 1 again (`reset`, `clear`).
    pub fn clear(&mut self) {
        self.facts.clear();
        self.order.clear();
        self.by_key.clear();
        self.by_template.clear();
        self.next_index = 1;
        self.next_timetag = 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn of_template_follows_insert_modify_remove_and_clear() {
        let mut s = FactStore::new();
        let (a, b) = (TemplateId(0), TemplateId(1));
        let f1 = s.insert(a, vec![Value::Integer(1)]).id;
        let f2 = s.insert(b, vec![Value::Integer(2)]).id;
        let f3 = s.insert(a, vec![Value::Integer(3)]).id;
        let ids = |s: &FactStore, t| s.of_template(t).map(|f| f.id).collect::<Vec<_>>();
        assert_eq!(ids(&s, a), vec![f1, f3]);
        assert_eq!(ids(&s, b), vec![f2]);
        s.modify(f1, vec![Value::Integer(9)]);
        assert_eq!(ids(&s, a), vec![f1, f3]);
        s.remove(f3);
        assert_eq!(ids(&s, a), vec![f1]);
        assert!(ids(&s, TemplateId(7)).is_empty());
        let all = |s: &FactStore| s.iter().map(|f| f.id).collect::<Vec<_>>();
        assert_eq!(all(&s), vec![f1, f2]);
        assert_eq!(s.ids_of_template(a).collect::<Vec<_>>(), vec![f1]);
        s.clear();
        assert!(ids(&s, a).is_empty() && ids(&s, b).is_empty());
        assert!(all(&s).is_empty() && s.ids_of_template(a).next().is_none());
    }

    #[test]
    fn iteration_stays_in_index_order_past_many_facts() {
        let mut s = FactStore::new();
        let t = TemplateId(0);
        let ids: Vec<FactId> = (0..500)
            .map(|i| s.insert(t, vec![Value::Integer(i)]).id)
            .collect();
        for id in ids.iter().step_by(3) {
            s.remove(*id);
        }
        let kept: Vec<FactId> = ids
            .iter()
            .enumerate()
            .filter(|(i, _)| i % 3 != 0)
            .map(|(_, id)| *id)
            .collect();
        assert_eq!(s.iter().map(|f| f.id).collect::<Vec<_>>(), kept);
        assert_eq!(s.ids_of_template(t).collect::<Vec<_>>(), kept);
        assert!(kept
            .iter()
            .all(|id| s.get(*id).is_some_and(|f| f.id == *id)));
    }
}
