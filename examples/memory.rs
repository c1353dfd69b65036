//! Memory with 100,000 facts and rules joining over them: resident memory before, at the
//! peak, and after retracting every fact. Run with
//! `cargo run --release --example memory [N]` (default N = 100000).

use clipsx::runtime::router::Capture;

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
    let base = rss_kib();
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
    let peak = rss_kib();
    let facts = env.facts().len();
    env.eval_str("(retract *)");
    let after = rss_kib();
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
    let after2 = rss_kib();
    println!(
        "items {n}: {facts} facts, {fired} rules fired in {:.2} s; RSS KiB: base {base}, peak {peak}, after retract {after}, after a second round {after2}",
        start.elapsed().as_secs_f64()
    );
}
