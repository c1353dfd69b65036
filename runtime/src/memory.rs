//! What `mem-used`, `mem-requests` and `release-mem` report. CLIPS counts the memory its own
//! allocator hands out to each environment; clipsx asks the host, through a [`MemoryProbe`]
//! the host registers once. A host whose global allocator is wrapped in [`Counting`] (the
//! `clipsx` binary's is) registers [`Counting::probe`]: the bytes and blocks the calling
//! thread allocated and has not freed, which is the environment's memory as long as it lives
//! on one thread (a block freed by another thread than the one that allocated it moves the
//! two threads' counts). Without a probe, [`in_use`] falls back to the process's resident
//! memory (Linux), with no count.

use std::alloc::{GlobalAlloc, Layout};
use std::cell::Cell;
use std::sync::OnceLock;

/// A global allocator that counts, per thread, the bytes and blocks allocated and not yet
/// freed (plain thread-local adds: no atomic operation on the allocation path).
pub struct Counting<A>(pub A);

thread_local! {
    static BYTES: Cell<i64> = const { Cell::new(0) };
    static BLOCKS: Cell<i64> = const { Cell::new(0) };
}

fn count(bytes: i64, blocks: i64) {
    // `try_with`: nothing is counted while the thread's locals are being torn down.
    let _ = BYTES.try_with(|b| b.set(b.get() + bytes));
    let _ = BLOCKS.try_with(|b| b.set(b.get() + blocks));
}

// SAFETY: every call is passed on to the wrapped allocator unchanged; counting only adds to
// thread-local integers, which never allocates.
unsafe impl<A: GlobalAlloc> GlobalAlloc for Counting<A> {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's guarantees for `layout` are those `A::alloc` needs.
        let p = unsafe { self.0.alloc(layout) };
        if !p.is_null() {
            count(layout.size() as i64, 1);
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as for `alloc`.
        let p = unsafe { self.0.alloc_zeroed(layout) };
        if !p.is_null() {
            count(layout.size() as i64, 1);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from this allocator (hence from `A`) with `layout`.
        unsafe { self.0.dealloc(ptr, layout) };
        count(-(layout.size() as i64), -1);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: `ptr` came from `A` with `layout`; the caller guarantees `new_size`.
        let p = unsafe { self.0.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            count(new_size as i64 - layout.size() as i64, 0);
        }
        p
    }
}

impl<A> Counting<A> {
    /// The probe of a host whose global allocator is a `Counting`; `release` gives the
    /// wrapped allocator's free memory back to the system.
    pub fn probe(release: fn() -> u64) -> MemoryProbe {
        MemoryProbe {
            in_use: thread_in_use,
            release,
        }
    }
}

/// The calling thread's live bytes and blocks, as [`Counting`] counted them.
fn thread_in_use() -> (u64, u64) {
    let bytes = BYTES.try_with(Cell::get).unwrap_or(0).max(0);
    let blocks = BLOCKS.try_with(Cell::get).unwrap_or(0).max(0);
    (bytes as u64, blocks as u64)
}

/// The questions `mem-used`, `mem-requests` and `release-mem` ask the allocator.
pub struct MemoryProbe {
    /// The bytes in live allocations and how many allocations are live.
    pub in_use: fn() -> (u64, u64),
    /// Gives free memory back to the operating system; answers how many bytes it gave.
    pub release: fn() -> u64,
}

static PROBE: OnceLock<MemoryProbe> = OnceLock::new();

/// Registers the allocator's probe (once per process; later calls are ignored).
pub fn set_probe(probe: MemoryProbe) {
    let _ = PROBE.set(probe);
}

/// Bytes in use and, when the allocator can tell, the number of live allocations.
pub fn in_use() -> (u64, Option<u64>) {
    match PROBE.get() {
        Some(p) => {
            let (bytes, count) = (p.in_use)();
            (bytes, Some(count))
        }
        None => (resident_bytes(), None),
    }
}

/// Gives free memory back to the operating system; the bytes given back (0 without a probe).
pub fn release() -> u64 {
    PROBE.get().map_or(0, |p| (p.release)())
}

/// The process's resident set size, from `/proc/self/status` (0 where there is none).
fn resident_bytes() -> u64 {
    let Ok(text) = std::fs::read_to_string("/proc/self/status") else {
        return 0;
    };
    text.lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        .map_or(0, |kb| kb * 1024)
}

impl crate::Environment {
    /// Gives back the room the environment's tables keep beyond what they hold (what CLIPS's
    /// `release-mem` does with its free lists), before the allocator is asked to return its
    /// free memory.
    pub fn release_spare_memory(&mut self) {
        self.facts.shrink_to_fit();
        self.templates.shrink_to_fit();
        self.rules.shrink_to_fit();
        self.deffacts.shrink_to_fit();
        self.deffunctions.shrink_to_fit();
        self.globals.shrink_to_fit();
        self.generics.shrink_to_fit();
        self.methods.shrink_to_fit();
        // The stacks of files being loaded or batched, and of running procedures.
        self.loading.shrink_to_fit();
        self.batch_input.shrink_to_fit();
        self.pending_batches.shrink_to_fit();
        self.unbound_context.shrink_to_fit();
        self.generic_calls.shrink_to_fit();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::alloc::System;

    #[test]
    fn counting_follows_allocations_reallocations_and_frees() {
        let counting = Counting(System);
        let before = thread_in_use();
        let layout = Layout::from_size_align(100, 8).unwrap();
        // SAFETY: the layout is valid and non-zero; each block is freed with its layout.
        unsafe {
            let p = counting.alloc(layout);
            assert_eq!(thread_in_use(), (before.0 + 100, before.1 + 1));
            let q = counting.realloc(p, layout, 300);
            assert_eq!(thread_in_use(), (before.0 + 300, before.1 + 1));
            counting.dealloc(q, Layout::from_size_align(300, 8).unwrap());
        }
        assert_eq!(thread_in_use(), before);
    }
}
