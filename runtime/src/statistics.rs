//! `(watch statistics)`: what `run` reports when it ends. The counts are sampled when the
//! run starts and after every firing; a mean is the rounded average of those samples, as
//! CLIPS 6.4 reports it. clipsx has no COOL instances, so their line always reads 0.

use crate::env::Environment;
use clipsx_lang::number::format_float;
use std::time::Instant;

/// One gauge: the sum and the maximum of its samples.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Gauge {
    sum: u64,
    max: u64,
}

impl Gauge {
    fn sample(&mut self, value: usize) {
        let value = value as u64;
        self.sum += value;
        self.max = self.max.max(value);
    }

    /// The mean over `samples` samples, rounded half up.
    fn mean(&self, samples: u64) -> u64 {
        ((self.sum as f64 / samples as f64) + 0.5) as u64
    }
}

/// The statistics of one `run`, from its start.
#[derive(Debug)]
pub(crate) struct RunStatistics {
    started: Instant,
    facts: Gauge,
    activations: Gauge,
}

impl RunStatistics {
    pub(crate) fn start(env: &Environment) -> RunStatistics {
        let mut stats = RunStatistics {
            started: Instant::now(),
            facts: Gauge::default(),
            activations: Gauge::default(),
        };
        stats.sample(env);
        stats
    }

    /// Samples the fact and activation counts (after a firing).
    pub(crate) fn sample(&mut self, env: &Environment) {
        self.facts.sample(env.facts.len());
        self.activations.sample(env.matcher.agenda.len());
    }

    /// The report, for `fired` rules in `seconds` of run time (`None`: too short to measure).
    pub(crate) fn report(&self, fired: i64, seconds: Option<f64>) -> String {
        let samples = fired.max(0) as u64 + 1;
        let mut text = format!("{fired} rules fired");
        match seconds {
            Some(s) if s > 0.0 => {
                text.push_str(&format!(
                    "        Run time is {} seconds.\n{} rules per second.\n",
                    format_float(s),
                    format_float(fired as f64 / s)
                ));
            }
            _ => text.push('\n'),
        }
        text.push_str(&format!(
            "{} mean number of facts ({} maximum).\n",
            self.facts.mean(samples),
            self.facts.max
        ));
        text.push_str("0 mean number of instances (0 maximum).\n");
        text.push_str(&format!(
            "{} mean number of activations ({} maximum).\n",
            self.activations.mean(samples),
            self.activations.max
        ));
        text
    }

    /// The report with the run time measured since the start, in whole microseconds (the
    /// resolution of CLIPS's clock: a run shorter than that reports no time).
    pub(crate) fn finish(&self, fired: i64) -> String {
        let micros = self.started.elapsed().as_micros();
        self.report(fired, Some(micros as f64 / 1e6))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(facts: Gauge, activations: Gauge) -> RunStatistics {
        RunStatistics {
            started: Instant::now(),
            facts,
            activations,
        }
    }

    #[test]
    fn means_are_rounded_averages_over_the_start_and_every_firing() {
        // Two facts at the start, four firings that assert two more.
        let s = stats(
            Gauge {
                sum: 2 + 3 + 4 + 4 + 4,
                max: 4,
            },
            Gauge {
                sum: 2 + 2 + 2 + 1,
                max: 2,
            },
        );
        assert_eq!(
            s.report(4, None),
            "4 rules fired\n3 mean number of facts (4 maximum).\n\
             0 mean number of instances (0 maximum).\n\
             1 mean number of activations (2 maximum).\n"
        );
        // 7 / 2 = 3.5 rounds up.
        let s = stats(Gauge { sum: 7, max: 5 }, Gauge::default());
        assert!(s
            .report(1, None)
            .contains("4 mean number of facts (5 maximum)"));
    }

    #[test]
    fn a_measured_run_time_gives_the_rate() {
        let text = stats(Gauge::default(), Gauge::default()).report(3, Some(0.5));
        assert!(
            text.starts_with(
                "3 rules fired        Run time is 0.5 seconds.\n6.0 rules per second.\n"
            ),
            "{text}"
        );
    }

    #[test]
    fn a_gauge_keeps_sum_and_maximum() {
        let mut g = Gauge::default();
        for v in [3, 9, 1] {
            g.sample(v);
        }
        assert_eq!(g, Gauge { sum: 13, max: 9 });
        assert_eq!(g.mean(3), 4);
    }
}
