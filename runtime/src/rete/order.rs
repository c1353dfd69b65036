//! A set that remembers insertion order and removes in constant time: the matcher's alpha and
//! beta memories, whose traversal order CLIPS's activation order depends on.

use crate::spare::ReleaseSpare;
use rustc_hash::FxHashMap;
use smallvec::SmallVec;
use std::hash::Hash;

/// Sets up to this many slots (holes included) find an item by searching, with no map.
const SEARCHED_UP_TO: usize = 16;

#[derive(Clone, Debug)]
pub struct InsertionOrder<T: Copy + Eq + Hash> {
    /// Most sets (an index bucket, a fact's blocks) hold one or two items: those stay
    /// inline, with no allocation.
    slots: SmallVec<[Option<T>; 2]>,
    live: usize,
    /// Where each item sits; made only when the set outgrows [`SEARCHED_UP_TO`] slots, since
    /// most sets (a token's children, an index bucket) stay tiny and a map per set would cost
    /// more than the search. Boxed, so that a small set is three words smaller.
    position: Option<Box<FxHashMap<T, usize>>>,
}

impl<T: Copy + Eq + Hash> Default for InsertionOrder<T> {
    fn default() -> Self {
        InsertionOrder {
            slots: SmallVec::new(),
            live: 0,
            position: None,
        }
    }
}

impl<T: Copy + Eq + Hash> InsertionOrder<T> {
    pub fn push(&mut self, item: T) {
        match &mut self.position {
            Some(position) => {
                position.insert(item, self.slots.len());
            }
            None if self.slots.len() >= SEARCHED_UP_TO => {
                let mut position = FxHashMap::default();
                position.reserve(self.slots.len() + 1);
                for (i, slot) in self.slots.iter().enumerate() {
                    if let Some(x) = slot {
                        position.insert(*x, i);
                    }
                }
                position.insert(item, self.slots.len());
                self.position = Some(Box::new(position));
            }
            None => {}
        }
        self.slots.push(Some(item));
        self.live += 1;
    }

    pub fn remove(&mut self, item: T) {
        let found = match &mut self.position {
            Some(position) => position.remove(&item),
            // Searched from the newest: items mostly go in the reverse of their coming.
            None => self.slots.iter().rposition(|s| *s == Some(item)),
        };
        let Some(i) = found else {
            return;
        };
        self.slots[i] = None;
        self.live -= 1;
        if self.position.is_none() {
            while matches!(self.slots.last(), Some(None)) {
                self.slots.pop();
            }
        } else if self.slots.len() > 32 && self.live < self.slots.len() / 2 {
            self.compact();
        }
    }

    fn compact(&mut self) {
        self.slots.retain(|s| s.is_some());
        if self.slots.len() < SEARCHED_UP_TO {
            self.position = None;
        } else if let Some(position) = &mut self.position {
            position.clear();
            for (i, item) in self.slots.iter().enumerate() {
                position.insert(item.expect("compacted"), i);
            }
            position.release_spare();
        }
        if self.slots.spilled() && self.slots.len() < self.slots.capacity() / 4 {
            self.slots.shrink_to_fit();
        }
    }

    /// Oldest first.
    pub fn iter(&self) -> impl DoubleEndedIterator<Item = T> + '_ {
        self.slots.iter().flatten().copied()
    }

    pub fn is_empty(&self) -> bool {
        self.live == 0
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

    #[test]
    fn small_sets_search_and_keep_order_when_they_grow_past_the_search_limit() {
        let mut s = InsertionOrder::default();
        for i in 0..10u32 {
            s.push(i);
        }
        s.remove(3);
        s.remove(9);
        s.remove(42);
        assert_eq!(s.iter().collect::<Vec<_>>(), vec![0, 1, 2, 4, 5, 6, 7, 8]);
        for i in 10..40u32 {
            s.push(i);
        }
        s.remove(0);
        s.remove(39);
        let expected: Vec<u32> = (1..39).filter(|i| ![3, 9].contains(i)).collect();
        assert_eq!(s.iter().collect::<Vec<_>>(), expected);
        for i in expected {
            s.remove(i);
        }
        assert!(s.is_empty());
        assert_eq!(s.iter().count(), 0);
    }
}
