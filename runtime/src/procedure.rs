//! Deffunctions as the evaluator calls them: the definition with its parameter names made
//! ready for a frame, and the word in a call that remembers which deffunction its name
//! resolved to.
//!
//! A call of a deffunction used to cost three hashed lookups of its name (does any module
//! define it, which key does the current module mean, the table entry) and one allocation
//! per parameter name. The call now finds its deffunction by index, and the frame shares the
//! parameter names.

use clipsx_lang::ast::{Deffunction, ResolveCache};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// A deffunction as the runtime keeps it. It reads as its definition (`Deref`).
pub struct Procedure {
    pub def: Deffunction,
    /// The parameter names, shared by every frame a call makes.
    pub params: Vec<Arc<str>>,
    /// The `$?rest` parameter's name.
    pub rest: Option<Arc<str>>,
}

impl Procedure {
    pub fn new(def: Deffunction) -> Procedure {
        Procedure {
            params: def
                .params
                .iter()
                .map(|p| Arc::from(p.text.as_str()))
                .collect(),
            rest: def.rest.as_ref().map(|r| Arc::from(r.text.as_str())),
            def,
        }
    }
}

impl std::ops::Deref for Procedure {
    type Target = Deffunction;

    fn deref(&self) -> &Deffunction {
        &self.def
    }
}

/// Epochs are unique across every environment of the process, so a tree evaluated by two
/// environments (or one environment after its definitions changed) never takes another's
/// entry for its own.
static NEXT_EPOCH: AtomicU64 = AtomicU64::new(1);

/// The tag bit of a deffunction entry. The function registry fills the same word with its
/// stamp in the upper half, and stamps never reach 2^31.
const TAG: u64 = 1 << 63;
const EPOCH_BITS: u32 = 40;
const MODULE_BITS: u32 = 8;
const INDEX_BITS: u32 = 15;

/// What a deffunction entry is valid for: one state of the environment's deffunction table
/// and modules (its epoch) and the module the call runs in. A name resolves through the
/// current module's imports, so the same call may mean another deffunction elsewhere.
pub(crate) struct CallCache {
    epoch: u64,
    /// The definition generation the epoch belongs to.
    generation: u64,
}

impl Default for CallCache {
    fn default() -> Self {
        CallCache {
            epoch: fresh_epoch(),
            generation: 0,
        }
    }
}

fn fresh_epoch() -> u64 {
    NEXT_EPOCH.fetch_add(1, Ordering::Relaxed) & ((1 << EPOCH_BITS) - 1)
}

impl CallCache {
    /// The epoch of the definitions' `generation` (a count that grows on every change to
    /// the deffunctions or the modules): a new one after a change.
    fn epoch(&mut self, generation: u64) -> u64 {
        if generation != self.generation {
            self.generation = generation;
            self.epoch = fresh_epoch();
        }
        self.epoch
    }

    /// The table index `cache` holds for a call in `module`, if it is valid now.
    pub(crate) fn lookup(
        &mut self,
        cache: &ResolveCache,
        generation: u64,
        module: usize,
    ) -> Option<usize> {
        let word = cache.get();
        if word & TAG == 0 {
            return None;
        }
        let index = (word & ((1 << INDEX_BITS) - 1)) as usize;
        let in_module = ((word >> INDEX_BITS) & ((1 << MODULE_BITS) - 1)) as usize;
        let epoch = (word >> (INDEX_BITS + MODULE_BITS)) & ((1 << EPOCH_BITS) - 1);
        (epoch == self.epoch(generation) && in_module == module).then_some(index)
    }

    /// Remembers in `cache` that its call, in `module`, means the deffunction at `index`.
    /// Nothing is remembered past the word's room (a module or table that large).
    pub(crate) fn store(
        &mut self,
        cache: &ResolveCache,
        generation: u64,
        module: usize,
        index: usize,
    ) {
        if module >= 1 << MODULE_BITS || index >= 1 << INDEX_BITS {
            return;
        }
        let epoch = self.epoch(generation);
        let word = TAG
            | (epoch << (INDEX_BITS + MODULE_BITS))
            | ((module as u64) << INDEX_BITS)
            | index as u64;
        cache.set(word);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_entry_holds_for_its_module_and_generation_only() {
        let mut calls = CallCache::default();
        let cache = ResolveCache::default();
        assert_eq!(calls.lookup(&cache, 0, 0), None);
        calls.store(&cache, 0, 3, 41);
        assert_eq!(calls.lookup(&cache, 0, 3), Some(41));
        // Another module's code resolves the name through its own imports.
        assert_eq!(calls.lookup(&cache, 0, 2), None);
        // A changed table or module list invalidates every entry.
        assert_eq!(calls.lookup(&cache, 1, 3), None);
        calls.store(&cache, 1, 3, 7);
        assert_eq!(calls.lookup(&cache, 1, 3), Some(7));
    }

    #[test]
    fn another_environment_never_takes_the_entry() {
        let (mut one, mut other) = (CallCache::default(), CallCache::default());
        let cache = ResolveCache::default();
        one.store(&cache, 5, 0, 1);
        assert_eq!(other.lookup(&cache, 5, 0), None);
        assert_eq!(one.lookup(&cache, 5, 0), Some(1));
    }

    #[test]
    fn what_does_not_fit_is_not_remembered() {
        let mut calls = CallCache::default();
        let cache = ResolveCache::default();
        calls.store(&cache, 0, 300, 1);
        calls.store(&cache, 0, 1, 1 << 20);
        assert_eq!(cache.get(), 0);
    }
}
