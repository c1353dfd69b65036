//! Hashing for the engine's sequential ids (the agenda's activation ids). A general hash
//! scatters consecutive ids over the whole table, so walking activations in the order they
//! were made touches a new cache line for each; this one keeps each run of 16 consecutive ids
//! in 16 consecutive buckets (one probe group of the table) and scatters the runs. Manners-128
//! runs about 3 % faster with it (the agenda's lookups by id were mostly cache misses); the
//! fact store's and the matcher's maps by fact id did not gain, so they keep `FxHashMap`.
//!
//! Scattering the runs, rather than keeping every id in order, keeps ids that share a
//! stride (every 1,024th id, say) from all landing in one bucket.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Ids that keep to their run of 16.
const RUN_BITS: u32 = 4;
/// A 64-bit multiplier with well-spread bits (the golden ratio's).
const SPREAD: u64 = 0x9E37_79B9_7F4A_7C15;
/// The bits of a hash the table keeps as an entry's tag.
const TAG: u64 = 0x7F << 57;

/// The hasher of [`IdMap`]; see the module documentation.
#[derive(Default, Clone, Copy)]
pub(crate) struct IdHasher(u64);

impl Hasher for IdHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    /// Only ids are hashed with it; other keys get a plain multiplicative hash.
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(5) ^ u64::from(b)).wrapping_mul(SPREAD);
        }
    }

    #[inline]
    fn write_u64(&mut self, id: u64) {
        // The table takes an entry's bucket from the low bits of its hash and its tag (what
        // a probe compares first) from the top seven. The lowest bits place the id in its
        // run, the middle ones come from the run's number, and the tag from the whole id,
        // so the 16 ids of a run, which share a probe group, have different tags.
        // (A product's low bits depend only on the factors' low bits: its high half is
        // folded in, or ids a power of two apart would share their low bits.)
        let product = (id >> RUN_BITS).wrapping_mul(SPREAD);
        let run = (product ^ (product >> 32)) << RUN_BITS;
        let tag = id.wrapping_mul(SPREAD) & TAG;
        self.0 = tag | (run & !TAG) | (id & ((1 << RUN_BITS) - 1));
    }
}

/// A map keyed by sequential ids.
pub(crate) type IdMap<K, V> = HashMap<K, V, BuildHasherDefault<IdHasher>>;

#[cfg(test)]
mod tests {
    use super::*;
    use std::hash::{BuildHasher, Hash};

    fn hash(id: u64) -> u64 {
        let mut h = BuildHasherDefault::<IdHasher>::default().build_hasher();
        id.hash(&mut h);
        h.finish()
    }

    #[test]
    fn a_run_of_ids_takes_consecutive_buckets_and_runs_scatter() {
        let middle = |h: u64| (h & !TAG) >> RUN_BITS;
        let base = hash(4096);
        let mut tags = std::collections::HashSet::new();
        for i in 0..16 {
            assert_eq!(hash(4096 + i) & 0xF, i);
            assert_eq!(middle(hash(4096 + i)), middle(base));
            tags.insert(hash(4096 + i) >> 57);
        }
        assert!(tags.len() > 8, "{} tags", tags.len());
        // The next run's buckets are elsewhere.
        assert_ne!(middle(hash(4112)), middle(base));
    }

    #[test]
    fn ids_with_a_common_stride_spread_over_the_probe_groups() {
        // 1,000 ids 1,024 apart, in a table of 2,048 buckets: 128 groups of 16, which a
        // probe reads whole. Each group should get about eight of them, none a crowd.
        let mut per_group = [0u32; 128];
        for k in 0..1000u64 {
            per_group[((hash(k * 1024) & 2047) >> RUN_BITS) as usize] += 1;
        }
        let used = per_group.iter().filter(|&&n| n > 0).count();
        let most = per_group.iter().max().copied().unwrap_or(0);
        assert!(
            used > 110 && most <= 20,
            "{used} groups used, {most} at most"
        );
    }

    #[test]
    fn the_map_finds_what_it_holds() {
        let mut m: IdMap<u64, u64> = IdMap::default();
        for id in (0..50_000u64).step_by(3) {
            m.insert(id, id * 2);
        }
        for id in 0..50_000u64 {
            assert_eq!(m.get(&id).copied(), (id % 3 == 0).then_some(id * 2));
        }
    }
}
