//! RL benchmarks (not timed tests): `cargo bench --bench rl`.
//!
//! * `(rl-select-goal)` latency on Blocksworld at its first decision: the observation
//!   (36 features), the mask (80 actions) and the policy's forward pass, through the Rust
//!   API and through the CLIPS call; the same on RCLL at its 21st decision (204 features,
//!   46 actions);
//! * training throughput (decisions per second) of `clipsx train` with 2 engines, on
//!   Blocksworld, on RCLL and on the one-decision bandit domain (`tests/rl/bandit.clp`), and the
//!   PPO update alone (samples per second).

use clipsx::rl::driver::Factory;
use clipsx::rl::observe::Decision;
use clipsx::rl::ppo::{update, Adam, Hyper, Samples};
use clipsx::rl::rng::Rng;
use clipsx::rl::select::{set_selector, with_state, Choice, PolicySelector, Selector};
use clipsx::rl::train::{train, TrainConfig};
use clipsx::rl::Policy;
use std::sync::Arc;
use std::time::Instant;

fn path(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

fn factory(file: &str) -> Arc<Factory> {
    let source = std::fs::read_to_string(path(file)).unwrap();
    Arc::new(move || {
        let mut env = clipsx::Environment::new();
        env.set_output(Box::new(clipsx::rl::driver::Quiet::new("bench")));
        if env.load_str(&source) {
            Ok(env)
        } else {
            Err("did not load".into())
        }
    })
}

/// `clipsx train` and `run` use mimalloc (src/bin/clipsx/main.rs); so does this benchmark.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Takes the first legal action `left` times, then halts the run at the next decision.
struct StopHere {
    left: usize,
}
impl Selector for StopHere {
    fn name(&self) -> &'static str {
        "stop"
    }
    fn select(&mut self, d: &Decision) -> Result<Choice, String> {
        if self.left == 0 {
            return Ok(Choice::Stop);
        }
        self.left -= 1;
        Ok(d.mask
            .iter()
            .position(|m| *m)
            .map_or(Choice::Decline, Choice::Action))
    }
}

/// `(rl-select-goal)` on `file` at its decision number `at` (0: the first).
fn select_latency(file: &str, at: usize) {
    let mut env = factory(file)().unwrap();
    set_selector(&mut env, Box::new(StopHere { left: at }));
    env.reset();
    env.set_global("GOAL-SELECTOR", clipsx::Value::symbol("rl"));
    env.rand = clipsx::runtime::random::CRand::new(1);
    env.run(None);
    let spaces = with_state(&mut env, |s, e| s.spaces(e)).unwrap();
    let policy = Arc::new(Policy::new(&spaces, &[64, 64], &[64, 64], 1));
    set_selector(&mut env, Box::new(PolicySelector::new(policy.clone())));
    let n = 20_000;
    let mut scratch = Default::default();
    let t = Instant::now();
    let mut legal = 0;
    for _ in 0..n {
        with_state(&mut env, |s, e| {
            s.observe(e, None).unwrap();
            let p = policy.predict(&s.decision.obs, &s.decision.mask, &mut scratch);
            legal = s.decision.legal();
            std::hint::black_box(p.map(|p| p.action));
        });
    }
    let rust = t.elapsed().as_secs_f64() / n as f64 * 1e6;
    let t = Instant::now();
    for _ in 0..n {
        std::hint::black_box(env.eval_str("(rl-select-goal)"));
    }
    let clips = t.elapsed().as_secs_f64() / n as f64 * 1e6;
    let facts = env.facts().len();
    println!(
        "rl-select-goal on {file} at decision {at} ({} features, {} actions, {} legal, {facts} facts):",
        spaces.obs_dim(),
        spaces.n_actions(),
        legal
    );
    println!("  observation + mask + forward (Rust API)  {rust:8.2} µs/call");
    println!("  (rl-select-goal) through eval_str         {clips:8.2} µs/call");
}

fn train_throughput(file: &str, steps: u64) {
    let dir = std::env::temp_dir().join(format!("clipsx-bench-rl-{}", std::process::id()));
    let mut config = TrainConfig {
        out: dir.join("p"),
        total_steps: steps,
        envs: 2,
        seed: 1,
        checkpoint_every: 0,
        ..Default::default()
    };
    config.hyper.n_steps = (steps / 4).max(1) as usize;
    let (_, p) = train(&config, factory(file), &mut |_| {}).unwrap();
    println!(
        "train {file} --envs 2: {} decisions, {} episodes in {:.2} s: {:.0} decisions/s (rollouts and updates)",
        p.steps, p.episodes, p.seconds, p.steps_per_sec
    );
    std::fs::remove_dir_all(&dir).ok();
}

fn update_throughput() {
    let spaces = clipsx::rl::Spaces::from_names(
        (0..36).map(|i| format!("f{i}()")).collect(),
        (0..80).map(|i| format!("A#{i}")).collect(),
    );
    let mut p = Policy::new(&spaces, &[64, 64], &[64, 64], 1);
    let mut adam = Adam::new(&mut p, 3e-4);
    let mut rng = Rng::new(2);
    let n = 4096;
    let s = Samples {
        obs_dim: 36,
        n_actions: 80,
        obs: (0..n * 36)
            .map(|_| (rng.uniform() < 0.3) as u8 as f32)
            .collect(),
        masks: (0..n * 80)
            .map(|i| i % 80 < 3 || rng.uniform() < 0.2)
            .collect(),
        actions: (0..n).map(|_| rng.below(3)).collect(),
        logp: vec![-1.0; n],
        advantages: (0..n).map(|_| rng.normal() as f32).collect(),
        returns: (0..n).map(|_| rng.normal() as f32).collect(),
    };
    let hyper = Hyper::default();
    let t = Instant::now();
    update(&mut p, &mut adam, &s, &hyper, &mut rng);
    let secs = t.elapsed().as_secs_f64();
    println!(
        "PPO update (36 -> 64 -> 64 -> 80 actor, 64 -> 64 -> 1 critic): {n} samples x 10 epochs in {secs:.2} s: {:.0} samples/s, {:.0} µs per minibatch of 64",
        n as f64 / secs,
        secs / (10.0 * (n / 64) as f64) * 1e6
    );
}

fn main() {
    // `cargo test --benches` runs this with --bench absent: do nothing then.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    // `cargo bench --bench rl -- select` runs the benchmarks whose name contains "select".
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let wanted = |name: &str| filter.is_empty() || filter.iter().any(|f| name.contains(f.as_str()));
    if wanted("select") {
        select_latency("domains/blocksworld.clp", 0);
        select_latency("domains/rcll.clp", 20);
    }
    if wanted("update") {
        update_throughput();
    }
    if wanted("train-bandit") {
        train_throughput("tests/rl/bandit.clp", 4096);
    }
    if wanted("train-blocksworld") {
        train_throughput("domains/blocksworld.clp", 1024);
    }
    if wanted("train-rcll") {
        train_throughput("domains/rcll.clp", 4096);
    }
}
