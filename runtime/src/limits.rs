//! Limits a host sets on an environment, so that a runaway program cannot take the host
//! down: how many facts may exist, how many rules one `run` may fire, how deep deffunction
//! calls may nest (and, in `eval.rs`, how many evaluation steps may be taken). Reaching a
//! limit is an error through the router, never a panic, and leaves the environment as it was
//! after the last completed operation.

use crate::env::Environment;
use crate::eval::{Eval, MAX_CALL_DEPTH};
use crate::facts::TemplateId;
use crate::value::Value;
use clipsx_lang::diagnostic::ErrorId;

/// The host's limits. The default has none but the call depth.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    /// The most facts the fact base may hold; an assert beyond it fails.
    pub max_facts: Option<usize>,
    /// The most rules one `run` fires; the run stops there with a warning.
    pub max_firings_per_run: Option<u64>,
    /// The deepest deffunction / method nesting.
    pub max_call_depth: usize,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            max_facts: None,
            max_firings_per_run: None,
            max_call_depth: MAX_CALL_DEPTH,
        }
    }
}

impl Environment {
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// Sets the limits from now on (facts already there stay).
    pub fn set_limits(&mut self, limits: Limits) {
        self.limits = limits;
    }

    /// Whether asserting this fact stays within `max_facts`: an identical fact that is already
    /// there (without fact duplication) adds nothing, so it always fits.
    pub fn check_fact_room(&mut self, template: TemplateId, fields: &[Value]) -> Eval<()> {
        let Some(max) = self.limits.max_facts else {
            return Ok(());
        };
        if self.facts.len() < max
            || (!self.settings.fact_duplication && self.facts.find(template, fields).is_some())
        {
            return Ok(());
        }
        Err(self.error(
            ErrorId::CLIPSX_FACT_LIMIT,
            format!(
                "Cannot assert another fact: the fact base holds the host's limit of {max} facts."
            ),
        ))
    }

    /// Whether `run` has fired as many rules as it may; reports it once if so.
    pub(crate) fn firing_limit_reached(&mut self, fired: i64) -> bool {
        let Some(max) = self.limits.max_firings_per_run else {
            return false;
        };
        if (fired as u64) < max {
            return false;
        }
        let _ = self.error(
            ErrorId::CLIPSX_FIRING_LIMIT,
            format!("Run stopped after {max} rule firings (the host's limit)."),
        );
        true
    }
}
