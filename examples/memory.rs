//! Memory with 100,000 facts and rules joining over them: the bytes the engine holds (live heap,
//! counted by a wrapping allocator) and the resident memory, before, at the peak, and after
//! retracting every fact. Run with `cargo run --release --example memory [N]` (default 100000).
//!
//! Live heap is what the engine keeps; resident memory also counts what the C allocator holds
//! on to after it was freed, which glibc does not hand back to the OS.

use clipsx::runtime::router::Capture;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator, counting the bytes currently allocated.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            LIVE.fetch_add(layout.size(), Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
            LIVE.fetch_add(new_size, Ordering::Relaxed);
        }
        p
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Live heap and resident memory, in KiB.
fn usage() -> String {
    format!(
        "heap {} KiB, RSS {} KiB",
        LIVE.load(Ordering::Relaxed) / 1024,
        rss_kib()
    )
}

fn rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find(|l| l.starts_with("VmRSS:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(0)
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100_000);
    let mut env = clipsx::Environment::new();
    env.set_output(Box::new(Capture::default()));
    env.load_str(
        "(deftemplate item (slot id) (slot group) (slot weight))
         (deftemplate group (slot id) (slot limit))
         (defrule heavy (group (id ?g) (limit ?l)) (item (id ?i) (group ?g) (weight ?w&:(> ?w ?l))) =>
            (assert (flag ?i)))
         (defrule pair (item (id ?i) (group ?g)) (flag ?i) (not (done ?i)) => (assert (done ?i)))",
    );
    env.reset();
    let base = usage();
    let start = std::time::Instant::now();
    for g in 0..100 {
        env.eval_str(&format!("(assert (group (id {g}) (limit 50)))"));
    }
    for i in 0..n {
        env.eval_str(&format!(
            "(assert (item (id {i}) (group {}) (weight {})))",
            i % 100,
            i % 97
        ));
    }
    let fired = env.run(None);
    let peak = usage();
    let facts = env.facts().len();
    env.eval_str("(retract *)");
    let after = usage();
    // A second round: memory must not keep growing.
    for i in 0..n {
        env.eval_str(&format!(
            "(assert (item (id {i}) (group {}) (weight {})))",
            i % 100,
            i % 97
        ));
    }
    env.run(None);
    env.eval_str("(retract *)");
    let after2 = usage();
    println!(
        "items {n}: {facts} facts, {fired} rules fired in {:.2} s\n  base:                {base}\n  peak:                {peak}\n  after (retract *):   {after}\n  after a second round: {after2}",
        start.elapsed().as_secs_f64()
    );
}
