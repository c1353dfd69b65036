//! `Slots`: the matcher's arena for tokens and alpha matches. Ids are slot numbers, reused
//! after removal; when the last slots empty, the arena gives its memory back, so a network
//! that held a million partial matches does not keep their room once they are gone.

use crate::spare::ReleaseSpare;

/// Values by slot number; a removed value's number may be handed out again.
pub(super) struct Slots<T> {
    items: Vec<Option<T>>,
    /// Emptied slots, most recent last. May hold numbers past the end or of slots filled
    /// again since (after the arena shrank and grew); `insert` skips those.
    free: Vec<u32>,
}

impl<T> Default for Slots<T> {
    fn default() -> Slots<T> {
        Slots {
            items: Vec::new(),
            free: Vec::new(),
        }
    }
}

impl<T> Slots<T> {
    /// Stores `value` in an empty slot and returns its number.
    pub(super) fn insert(&mut self, value: T) -> u32 {
        while let Some(i) = self.free.pop() {
            if let Some(slot @ None) = self.items.get_mut(i as usize) {
                *slot = Some(value);
                return i;
            }
        }
        self.items.push(Some(value));
        (self.items.len() - 1) as u32
    }

    /// Empties slot `i`, returning what it held.
    pub(super) fn remove(&mut self, i: u32) -> Option<T> {
        let value = self.items.get_mut(i as usize)?.take()?;
        if i as usize + 1 == self.items.len() {
            while matches!(self.items.last(), Some(None)) {
                self.items.pop();
            }
            self.shrink();
        } else {
            self.free.push(i);
        }
        Some(value)
    }

    pub(super) fn get(&self, i: u32) -> Option<&T> {
        self.items.get(i as usize)?.as_ref()
    }

    pub(super) fn get_mut(&mut self, i: u32) -> Option<&mut T> {
        self.items.get_mut(i as usize)?.as_mut()
    }

    /// How many slots the arena spans, empty ones included.
    #[cfg(test)]
    pub(super) fn span(&self) -> usize {
        self.items.len()
    }

    /// How many slots hold a value.
    #[cfg(test)]
    pub(super) fn len(&self) -> usize {
        self.items.iter().filter(|v| v.is_some()).count()
    }

    #[cfg(test)]
    pub(super) fn contains(&self, i: u32) -> bool {
        self.get(i).is_some()
    }

    /// Releases memory once at most a quarter of the room is in use.
    fn shrink(&mut self) {
        let capacity = self.items.capacity();
        self.items.release_spare();
        if self.items.capacity() < capacity {
            let len = self.items.len();
            self.free.retain(|&i| (i as usize) < len);
            self.free.release_spare();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Slots;

    #[test]
    fn numbers_are_reused_and_stale_free_entries_are_skipped() {
        let mut s = Slots::default();
        let a = s.insert("a");
        let b = s.insert("b");
        let c = s.insert("c");
        assert_eq!((a, b, c), (0, 1, 2));
        assert_eq!(s.remove(b), Some("b"));
        assert_eq!(s.remove(b), None);
        assert_eq!(s.insert("d"), b);
        // Removing the last slots shrinks the arena; numbers past the end are not reused.
        assert_eq!(s.remove(c), Some("c"));
        assert_eq!(s.remove(b), Some("d"));
        assert!(!s.contains(b) && !s.contains(c));
        assert_eq!(s.insert("e"), 1);
        assert_eq!(s.insert("f"), 2);
        assert_eq!(s.get(a), Some(&"a"));
        assert_eq!(s.get(9), None);
    }

    #[test]
    fn emptying_the_arena_gives_its_memory_back() {
        let mut s = Slots::default();
        let ids: Vec<u32> = (0..100_000).map(|i| s.insert(i)).collect();
        assert!(s.items.capacity() >= 100_000);
        // Removed in an order that empties the tail last.
        for &i in ids.iter().step_by(2).chain(ids.iter().skip(1).step_by(2)) {
            s.remove(i);
        }
        assert!(s.items.is_empty());
        assert!(s.items.capacity() <= 128, "capacity {}", s.items.capacity());
        assert!(
            s.free.capacity() <= 128,
            "free capacity {}",
            s.free.capacity()
        );
        assert_eq!(s.insert(7), 0);
    }
}
