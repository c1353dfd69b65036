//! Memory with 100,000 facts and rules joining over them: the bytes the engine holds (live heap,
//! counted by a wrapping allocator) and the resident memory, before, at the peak, and after
//! retracting every fact. Run with `cargo run --release --example memory [N]` (default 100000).
//!
//! Live heap is what the engine keeps; resident memory also counts what the C allocator holds
//! on to after it was freed, which glibc does not hand back to the OS.

use clipsx::runtime::router::Capture;
mod common;

use common::usage;

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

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
