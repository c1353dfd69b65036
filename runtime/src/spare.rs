//! Giving back the room of collections that emptied out. Maps and vectors keep their largest
//! capacity forever; the fact base and the matcher's memories call `release_spare` after a
//! removal so that memory returns once the facts are gone. Shrinking only below a quarter of
//! the capacity, to twice the length, keeps the cost amortised constant per removal.

use std::collections::HashMap;
use std::hash::{BuildHasher, Hash};

/// Below this capacity nothing is worth giving back.
const SMALL: usize = 64;

pub(crate) trait ReleaseSpare {
    /// Shrinks the collection when at most a quarter of its capacity is in use.
    fn release_spare(&mut self);
}

impl<K: Eq + Hash, V, S: BuildHasher> ReleaseSpare for HashMap<K, V, S> {
    fn release_spare(&mut self) {
        if self.capacity() > SMALL && self.len() < self.capacity() / 4 {
            self.shrink_to((self.len() * 2).max(SMALL));
        }
    }
}

impl<T> ReleaseSpare for Vec<T> {
    fn release_spare(&mut self) {
        if self.capacity() > SMALL && self.len() < self.capacity() / 4 {
            self.shrink_to((self.len() * 2).max(SMALL));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ReleaseSpare;
    use std::collections::HashMap;

    #[test]
    fn shrinks_only_when_mostly_empty() {
        let mut m: HashMap<u32, u32> = (0..10_000).map(|i| (i, i)).collect();
        m.retain(|&k, _| k < 5_000);
        let half = m.capacity();
        m.release_spare();
        assert_eq!(m.capacity(), half, "half full: kept");
        m.retain(|&k, _| k < 100);
        m.release_spare();
        assert!(m.capacity() < 1_000, "capacity {}", m.capacity());
        assert_eq!(m.len(), 100);

        let mut v: Vec<u32> = (0..10_000).collect();
        v.truncate(10);
        v.release_spare();
        assert!(v.capacity() <= 64);
        assert_eq!(v, (0..10).collect::<Vec<_>>());
    }
}
