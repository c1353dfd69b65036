//! What `mem-used`, `mem-requests` and `release-mem` report. CLIPS counts the memory its own
//! allocator hands out; clipsx asks the host's allocator, through a [`MemoryProbe`] the host
//! registers once (the `clipsx` binary registers one that walks mimalloc's heap when asked,
//! so allocating costs nothing more). Without a probe, [`in_use`] falls back to the
//! process's resident memory (Linux), with no count.

use std::sync::OnceLock;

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
        // The spare argument vectors of builtin calls.
        self.arg_vecs = Default::default();
    }
}
