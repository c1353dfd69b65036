//! Playing one episode of a loaded domain: reset, choose the library's selector, seed, run.
//! `train` and `eval` both go through here, so they drive the same `.clp` rules as
//! `clipsx run`.

use crate::select::{episode, finish_episode, Episode};
use clipsx_runtime::router::{is_error_stream, Output};
use clipsx_runtime::{Environment, Value};

/// Makes a new environment with the domain loaded (each thread calls it for its own).
pub type Factory = dyn Fn() -> Result<Environment, String> + Send + Sync;

/// Plays one episode: `(reset)`, `?*GOAL-SELECTOR*` = `selector`, the goal trace off,
/// `(seed seed)`, `(run)`; the episode ends when the domain ends it or the run stops.
pub fn play(env: &mut Environment, selector: &str, seed: u32) -> Episode {
    begin(env, selector, seed);
    env.run(None);
    finish_episode(env);
    episode(env)
}

/// The start of [`play`], for drivers that run the episode themselves: `(reset)`,
/// `?*GOAL-SELECTOR*` = `selector`, the goal trace off, `(seed seed)`.
pub fn begin(env: &mut Environment, selector: &str, seed: u32) {
    env.reset();
    env.set_global("GOAL-SELECTOR", Value::symbol(selector));
    env.set_global("GOAL-TRACE", Value::boolean(false));
    env.rand = clipsx_runtime::random::CRand::new(seed);
}

/// Whether the environment holds a goal-reasoning domain that can use `selector`.
pub fn check_selector(env: &Environment, selector: &str) -> Result<(), String> {
    if env.global("GOAL-SELECTOR").is_none() {
        return Err("not a goal-reasoning domain (it does not (require goal-reasoning))".into());
    }
    let known = matches!(selector, "priority" | "central" | "random" | "rl")
        || env
            .visible_deffunction(&format!("goal-select-{selector}"))
            .is_some();
    if known {
        Ok(())
    } else {
        Err(format!(
            "unknown selector {selector}: the selectors are priority (or central), random, rl, and NAME for a deffunction goal-select-NAME"
        ))
    }
}

/// An output that drops the program's printing and passes its first error lines to the
/// process's standard error (a domain's errors must not go unseen, nor flood).
pub struct Quiet {
    pub label: String,
    pub errors_left: usize,
    line: String,
}

impl Quiet {
    pub fn new(label: impl Into<String>) -> Quiet {
        Quiet {
            label: label.into(),
            errors_left: 20,
            line: String::new(),
        }
    }
}

impl Output for Quiet {
    fn write(&mut self, logical_name: &str, text: &str) {
        if !is_error_stream(logical_name) || self.errors_left == 0 {
            return;
        }
        self.line.push_str(text);
        while let Some(i) = self.line.find('\n') {
            let l: String = self.line.drain(..=i).collect();
            if self.errors_left > 0 {
                self.errors_left -= 1;
                eprint!("[{}] {l}", self.label);
                if self.errors_left == 0 {
                    eprintln!("[{}] (further errors not shown)", self.label);
                }
            }
        }
    }
}
