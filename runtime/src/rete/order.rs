//! A set that remembers insertion order and removes in constant time: the matcher's alpha and
//! beta memories, whose traversal order CLIPS's activation order depends on.

use crate::spare::ReleaseSpare;
use rustc_hash::FxHashMap;
use std::hash::Hash;

#[derive(Clone, Debug)]
pub struct InsertionOrder<T: Copy + Eq + Hash> {
    slots: Vec<Option<T>>,
    position: FxHashMap<T, usize>,
}

impl<T: Copy + Eq + Hash> Default for InsertionOrder<T> {
    fn default() -> Self {
        InsertionOrder {
            slots: Vec::new(),
            position: FxHashMap::default(),
        }
    }
}

impl<T: Copy + Eq + Hash> InsertionOrder<T> {
    pub fn push(&mut self, item: T) {
        self.position.insert(item, self.slots.len());
        self.slots.push(Some(item));
    }

    pub fn remove(&mut self, item: T) {
        if let Some(i) = self.position.remove(&item) {
            self.slots[i] = None;
            if self.slots.len() > 32 && self.position.len() < self.slots.len() / 2 {
                self.compact();
            }
        }
    }

    fn compact(&mut self) {
        self.slots.retain(Option::is_some);
        for (i, item) in self.slots.iter().enumerate() {
            self.position.insert(item.expect("compacted"), i);
        }
        self.slots.release_spare();
        self.position.release_spare();
    }

    /// Oldest first.
    pub fn iter(&self) -> impl DoubleEndedIterator<Item = T> + '_ {
        self.slots.iter().flatten().copied()
    }

    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_order_across_removals_and_compaction() {
        let mut s = InsertionOrder::default();
        for i in 0..100u32 {
            s.push(i);
        }
        for i in (0..100u32).filter(|i| i % 3 != 0) {
            s.remove(i);
        }
        let left: Vec<u32> = s.iter().collect();
        assert_eq!(left, (0..100).filter(|i| i % 3 == 0).collect::<Vec<_>>());
        s.push(7);
        assert_eq!(s.iter().last(), Some(7));
        assert_eq!(s.iter().rev().next(), Some(7));
        assert_eq!(s.iter().count(), 35);
    }
}
