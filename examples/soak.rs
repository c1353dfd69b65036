//! A soak run: many Blocksworld episodes in one environment, one after another, as RL training
//! plays them (`(seed G)`, `(reset)`, `(run)` with the random selector). Every tenth of the
//! way it prints the games per second and the memory, which must stay flat.
//! Run with `cargo run --release --example soak [GAMES]` (default 5000).

mod common;

use clipsx::runtime::router::Capture;
use clipsx::Value;

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

fn main() {
    let games: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(5000);
    let domain = concat!(env!("CARGO_MANIFEST_DIR"), "/domains/blocksworld.clp");
    let mut env = clipsx::Environment::new();
    env.set_output(Box::new(Capture::default()));
    let loaded = std::fs::read_to_string(domain)
        .map(|text| env.load_str(&text))
        .unwrap_or(false);
    if !loaded {
        eprintln!("soak: cannot load {domain}");
        std::process::exit(1);
    }
    let segment = (games / 10).max(1);
    let start = std::time::Instant::now();
    let mut last = start;
    let mut points = 0i64;
    let mut firings = 0i64;
    println!("games  games/s  firings/s  {}", "memory");
    for game in 1..=games {
        env.eval_str(&format!("(seed {game})"));
        env.reset();
        env.eval_str("(bind ?*GOAL-SELECTOR* random)");
        firings += env.run(None);
        if let Some(Value::Integer(p)) =
            env.eval_str("(fact-slot-value (nth$ 1 (find-all-facts ((?s bw-score)) TRUE)) points)")
        {
            points += p;
        }
        if game % segment == 0 {
            let now = std::time::Instant::now();
            let seconds = (now - last).as_secs_f64();
            println!(
                "{game:>5}  {:>7.1}  {:>9.0}  {}",
                segment as f64 / seconds,
                firings as f64 / seconds,
                common::usage()
            );
            firings = 0;
            last = now;
        }
    }
    println!(
        "{games} games in {:.1} s, mean score {:.2}",
        start.elapsed().as_secs_f64(),
        points as f64 / games as f64
    );
}
