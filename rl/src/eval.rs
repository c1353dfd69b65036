//! `clipsx eval`: the same seeded episodes with each selector, and the score statistics.

use crate::driver::{check_selector, play, Factory, Quiet};
use crate::policy::Policy;
use crate::select::{set_selector, PolicySelector};
use serde_json::json;
use std::sync::Arc;

/// N, mean, median, sample standard deviation (n − 1), min and max.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    pub n: usize,
    pub mean: f64,
    pub median: f64,
    pub stdev: f64,
    pub min: f64,
    pub max: f64,
}

impl Stats {
    pub fn of(xs: &[f64]) -> Stats {
        let n = xs.len();
        if n == 0 {
            return Stats::default();
        }
        let mut s = xs.to_vec();
        s.sort_by(|a, b| a.total_cmp(b));
        let mean = s.iter().sum::<f64>() / n as f64;
        let median = if n % 2 == 1 {
            s[n / 2]
        } else {
            (s[n / 2 - 1] + s[n / 2]) / 2.0
        };
        let stdev = if n > 1 {
            (s.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        Stats {
            n,
            mean,
            median,
            stdev,
            min: s[0],
            max: s[n - 1],
        }
    }

    pub fn to_json(&self) -> serde_json::Value {
        json!({"n": self.n, "mean": self.mean, "median": self.median, "stdev": self.stdev,
               "min": self.min, "max": self.max})
    }
}

/// One selector's results.
#[derive(Clone, Debug)]
pub struct SelectorResult {
    pub selector: String,
    pub scores: Vec<f64>,
    pub score: Stats,
    /// rl-select-goal decisions per episode (0 for the library's own selectors).
    pub decisions: Stats,
}

/// Plays `games` episodes (seeds `seed`, `seed + 1`, ...) with each selector. `rl` needs
/// `policy`.
pub fn evaluate(
    factory: &Factory,
    selectors: &[String],
    policy: Option<Arc<Policy>>,
    games: usize,
    seed: u32,
) -> Result<Vec<SelectorResult>, String> {
    let seeds: Vec<u32> = (0..games).map(|g| seed.wrapping_add(g as u32)).collect();
    evaluate_seeds(factory, selectors, policy, &seeds)
}

/// The seeds of the domain's benchmark set: its global `?*BENCHMARK-SEEDS*` (integers),
/// if it defines one.
pub fn benchmark_seeds(factory: &Factory) -> Result<Option<Vec<u32>>, String> {
    let env = factory()?;
    let Some(v) = env.global("BENCHMARK-SEEDS") else {
        return Ok(None);
    };
    let mut seeds = Vec::new();
    for x in crate::facts::fields(&v) {
        match x {
            clipsx_runtime::Value::Integer(i) if *i >= 0 && *i <= u32::MAX as i64 => {
                seeds.push(*i as u32)
            }
            other => {
                return Err(format!(
                    "?*BENCHMARK-SEEDS* holds {}, not a seed (a non-negative integer)",
                    other.display()
                ))
            }
        }
    }
    Ok(Some(seeds))
}

/// Plays one episode per seed with each selector. `rl` needs `policy`.
pub fn evaluate_seeds(
    factory: &Factory,
    selectors: &[String],
    policy: Option<Arc<Policy>>,
    seeds: &[u32],
) -> Result<Vec<SelectorResult>, String> {
    let games = seeds.len();
    let mut out = Vec::new();
    for name in selectors {
        let mut env = factory()?;
        env.set_output(Box::new(Quiet::new(name.clone())));
        check_selector(&env, name)?;
        if name == "rl" {
            let Some(p) = &policy else {
                return Err("the rl selector needs --policy FILE".into());
            };
            set_selector(&mut env, Box::new(PolicySelector::new(p.clone())));
            env.reset();
            crate::select::with_state(&mut env, |s, e| s.spaces(e).map(|_| ()))
                .map_err(|e| format!("the policy does not fit this domain: {e}"))?;
        }
        let mut scores = Vec::with_capacity(games);
        let mut decisions = Vec::with_capacity(games);
        for &seed in seeds {
            let ep = play(&mut env, name, seed);
            scores.push(ep.score);
            decisions.push(ep.decisions as f64);
        }
        out.push(SelectorResult {
            selector: name.clone(),
            score: Stats::of(&scores),
            decisions: Stats::of(&decisions),
            scores,
        });
    }
    Ok(out)
}

/// The table `clipsx eval` prints.
pub fn table(results: &[SelectorResult]) -> String {
    let mut s = format!(
        "{:<10} {:>5} {:>8} {:>8} {:>8} {:>8} {:>8}\n",
        "selector", "N", "mean", "median", "stdev", "min", "max"
    );
    for r in results {
        let t = &r.score;
        s += &format!(
            "{:<10} {:>5} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3}\n",
            r.selector, t.n, t.mean, t.median, t.stdev, t.min, t.max
        );
    }
    s
}

/// The `--json` object: keyed by selector, each with `score` {n, mean, median, stdev, min,
/// max} and `rl_decisions` per episode.
pub fn to_json(results: &[SelectorResult]) -> serde_json::Value {
    let mut m = serde_json::Map::new();
    for r in results {
        m.insert(
            r.selector.clone(),
            json!({"score": r.score.to_json(), "rl_decisions": r.decisions.to_json()}),
        );
    }
    serde_json::Value::Object(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_of_scores() {
        let s = Stats::of(&[2.0, 8.0, 6.0, 0.0]);
        assert_eq!(
            (s.n, s.mean, s.median, s.min, s.max),
            (4, 4.0, 4.0, 0.0, 8.0)
        );
        assert!((s.stdev - (40.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(Stats::of(&[]).n, 0);
    }
}
