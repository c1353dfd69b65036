//! `Slots`: the matcher's arena for tokens and alpha matches. Ids are slot numbers, reused
//! after removal. The slots live in fixed-size chunks, so the arena grows without moving what
//! it holds; when the last slots empty, whole chunks go, so a network that held a million
//! partial matches does not keep their room once they are gone.

/// Slots per chunk.
const CHUNK: usize = 1024;

/// Values by slot number; a removed value's number may be handed out again.
pub(super) struct Slots<T> {
    chunks: Vec<Box<[Option<T>; CHUNK]>>,
    /// One past the highest slot in use: slots from here on are empty.
    end: usize,
    /// Emptied slots, most recent last. May hold numbers past the end or of slots filled
    /// again since (after the arena shrank and grew); `insert` skips those.
    free: Vec<u32>,
}

impl<T> Default for Slots<T> {
    fn default() -> Slots<T> {
        Slots {
            chunks: Vec::new(),
            end: 0,
            free: Vec::new(),
        }
    }
}

impl<T> Slots<T> {
    fn slot(&self, i: usize) -> Option<&Option<T>> {
        self.chunks.get(i / CHUNK).map(|c| &c[i % CHUNK])
    }

    fn slot_mut(&mut self, i: usize) -> Option<&mut Option<T>> {
        self.chunks.get_mut(i / CHUNK).map(|c| &mut c[i % CHUNK])
    }

    /// Stores `value` in an empty slot and returns its number.
    pub(super) fn insert(&mut self, value: T) -> u32 {
        while let Some(i) = self.free.pop() {
            if (i as usize) < self.end {
                if let Some(slot @ None) = self.slot_mut(i as usize) {
                    *slot = Some(value);
                    return i;
                }
            }
        }
        let i = self.end;
        if i == self.chunks.len() * CHUNK {
            let chunk: Box<[Option<T>]> = (0..CHUNK).map(|_| None).collect();
            self.chunks.push(
                chunk
                    .try_into()
                    .unwrap_or_else(|_| unreachable!("CHUNK slots")),
            );
        }
        *self.slot_mut(i).expect("room made") = Some(value);
        self.end += 1;
        i as u32
    }

    /// Empties slot `i`, returning what it held.
    #[cfg(test)]
    pub(super) fn remove(&mut self, i: u32) -> Option<T> {
        let value = self.slot_mut(i as usize)?.take()?;
        self.freed(i);
        Some(value)
    }

    /// Empties slot `i`, dropping what it held where it lies (no move out); whether it held
    /// anything.
    pub(super) fn free(&mut self, i: u32) -> bool {
        match self.slot_mut(i as usize) {
            Some(slot @ Some(_)) => *slot = None,
            _ => return false,
        }
        self.freed(i);
        true
    }

    /// Slot `i` was just emptied: the end moves down past empty slots, or `i` is free.
    fn freed(&mut self, i: u32) {
        if i as usize + 1 == self.end {
            while self.end > 0 && matches!(self.slot(self.end - 1), Some(None)) {
                self.end -= 1;
            }
            self.shrink();
        } else {
            self.free.push(i);
        }
    }

    pub(super) fn get(&self, i: u32) -> Option<&T> {
        self.slot(i as usize)?.as_ref()
    }

    pub(super) fn get_mut(&mut self, i: u32) -> Option<&mut T> {
        self.slot_mut(i as usize)?.as_mut()
    }

    /// How many slots the arena spans, empty ones included.
    #[cfg(test)]
    pub(super) fn span(&self) -> usize {
        self.end
    }

    /// How many slots hold a value.
    #[cfg(test)]
    pub(super) fn len(&self) -> usize {
        (0..self.end)
            .filter(|&i| matches!(self.slot(i), Some(Some(_))))
            .count()
    }

    #[cfg(test)]
    pub(super) fn contains(&self, i: u32) -> bool {
        self.get(i).is_some()
    }

    /// Drops the chunks past the end but one (kept so that an arena that shrinks and grows
    /// around a chunk boundary does not make and drop a chunk each time).
    fn shrink(&mut self) {
        let wanted = self.end.div_ceil(CHUNK) + 1;
        if self.chunks.len() > wanted {
            self.chunks.truncate(wanted);
            self.chunks.shrink_to_fit();
            let end = self.end;
            self.free.retain(|&i| (i as usize) < end);
            self.free.shrink_to_fit();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Slots, CHUNK};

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
        assert!(s.chunks.len() * CHUNK >= 100_000);
        // Removed in an order that empties the tail last.
        for &i in ids.iter().step_by(2).chain(ids.iter().skip(1).step_by(2)) {
            assert!(s.free(i));
        }
        assert_eq!(s.end, 0);
        assert!(s.chunks.len() <= 1, "chunks left: {}", s.chunks.len());
        assert!(
            s.free.capacity() <= 128,
            "free capacity {}",
            s.free.capacity()
        );
        assert_eq!(s.insert(7), 0);
    }
}
