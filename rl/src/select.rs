//! The per-environment RL state (spaces of the current episode, the active selector, the
//! episode's score) and the selectors: a loaded policy, masked uniform random, and the
//! trainer's (in `train.rs`).

use crate::nn::masked;
use crate::observe::{Decision, Observer};
use crate::policy::Policy;
use crate::rng::Rng;
use crate::spaces::{self, Spaces};
use clipsx_runtime::Environment;
use std::sync::Arc;

/// What a selector answers.
pub enum Choice {
    /// This legal action.
    Action(usize),
    /// Nothing (rl-select-goal returns FALSE).
    Decline,
    /// Stop the run: rl-select-goal halts the engine and returns FALSE (training is over).
    Stop,
}

/// Chooses among the legal actions of a decision.
pub trait Selector: Send {
    fn name(&self) -> &'static str;
    /// Whether this selector can act in `spaces` (a policy checks its schema).
    fn check(&self, _spaces: &Spaces) -> Result<(), String> {
        Ok(())
    }
    fn select(&mut self, d: &Decision) -> Result<Choice, String>;
    /// A reward reported by `(rl-reward)` since the last decision.
    fn reward(&mut self, _r: f64) {}
    /// The episode is over (`(rl-episode-end)`, or the run stopped). `truncated` holds the
    /// observation at the end when the domain says the episode was cut short (a time
    /// limit) rather than finished: the trainer bootstraps from it, as SB3 does.
    fn episode_end(&mut self, _truncated: Option<&[f32]>) {}
    /// The policy this selector follows, if any.
    fn policy(&self) -> Option<Arc<Policy>> {
        None
    }
}

/// The argmax of the policy's masked logits (or a sample of them).
pub struct PolicySelector {
    pub policy: Arc<Policy>,
    pub sample: Option<Rng>,
    scratch: [Vec<f32>; 2],
}

impl PolicySelector {
    pub fn new(policy: Arc<Policy>) -> PolicySelector {
        PolicySelector {
            policy,
            sample: None,
            scratch: Default::default(),
        }
    }
}

impl Selector for PolicySelector {
    fn name(&self) -> &'static str {
        "policy"
    }
    fn check(&self, spaces: &Spaces) -> Result<(), String> {
        self.policy.check(spaces)
    }
    fn policy(&self) -> Option<Arc<Policy>> {
        Some(self.policy.clone())
    }
    fn select(&mut self, d: &Decision) -> Result<Choice, String> {
        let logits = self.policy.logits(&d.obs, &mut self.scratch);
        let a = match &mut self.sample {
            None => crate::nn::argmax_masked(&logits, &d.mask),
            Some(rng) => rng.categorical(&masked(&logits, &d.mask).logp, &d.mask),
        };
        Ok(a.map_or(Choice::Decline, Choice::Action))
    }
}

/// A legal action drawn uniformly (seeded).
pub struct RandomSelector {
    pub rng: Rng,
}

impl Selector for RandomSelector {
    fn name(&self) -> &'static str {
        "random"
    }
    fn select(&mut self, d: &Decision) -> Result<Choice, String> {
        let legal: Vec<usize> = (0..d.mask.len()).filter(|&i| d.mask[i]).collect();
        if legal.is_empty() {
            return Ok(Choice::Decline);
        }
        Ok(Choice::Action(legal[self.rng.below(legal.len())]))
    }
}

/// The running episode, as the drivers (run, train, eval) read it.
#[derive(Clone, Debug, Default)]
pub struct Episode {
    /// The sum of `(rl-reward)` since the reset.
    pub score: f64,
    pub decisions: u64,
    pub ended: bool,
}

/// Everything RL an environment holds (an [`Environment`] extension).
#[derive(Default)]
pub struct RlState {
    /// The reset count the spaces and the episode belong to.
    epoch: Option<u64>,
    pub spaces: Option<Arc<Spaces>>,
    observer: Option<Observer>,
    pub selector: Option<Box<dyn Selector>>,
    pub episode: Episode,
    pub decision: Decision,
}

impl RlState {
    /// Starts a new episode if the environment was reset since the last call.
    fn sync(&mut self, env: &Environment) {
        if self.epoch != Some(env.reset_count()) {
            self.epoch = Some(env.reset_count());
            self.spaces = None;
            self.observer = None;
            self.episode = Episode::default();
        }
    }

    /// The spaces of this episode, computed on first use after the reset.
    pub fn spaces(&mut self, env: &Environment) -> Result<Arc<Spaces>, String> {
        self.sync(env);
        if let Some(s) = &self.spaces {
            return Ok(s.clone());
        }
        let s = Arc::new(spaces::compute(env)?);
        if let Some(sel) = &self.selector {
            sel.check(&s)?;
        }
        self.observer = Some(Observer::new(env, &s));
        self.spaces = Some(s.clone());
        Ok(s)
    }

    /// Fills `self.decision` from the current facts.
    pub fn observe(
        &mut self,
        env: &Environment,
        candidates: Option<&[clipsx_runtime::Value]>,
    ) -> Result<Arc<Spaces>, String> {
        let s = self.spaces(env)?;
        if let Some(o) = &mut self.observer {
            o.observe(env, &s, candidates, &mut self.decision);
        }
        Ok(s)
    }

    pub fn reward(&mut self, env: &Environment, r: f64) {
        self.sync(env);
        self.episode.score += r;
        if let Some(s) = &mut self.selector {
            s.reward(r);
        }
    }

    /// Ends the episode once (later calls do nothing until the next reset); `truncated`:
    /// cut short, not finished (see [`Selector::episode_end`]).
    pub fn end_episode(&mut self, env: &Environment, truncated: bool) {
        self.sync(env);
        if self.episode.ended {
            return;
        }
        self.episode.ended = true;
        let obs = if truncated && self.selector.is_some() && self.observe(env, None).is_ok() {
            Some(std::mem::take(&mut self.decision.obs))
        } else {
            None
        };
        if let Some(s) = &mut self.selector {
            s.episode_end(obs.as_deref());
        }
    }
}

/// Runs `f` with the environment's RL state taken out of it (so `f` may read the
/// environment), then puts the state back.
pub fn with_state<R>(
    env: &mut Environment,
    f: impl FnOnce(&mut RlState, &mut Environment) -> R,
) -> R {
    let mut state = env
        .take_extension::<RlState>()
        .unwrap_or_else(|| Box::new(RlState::default()));
    let r = f(&mut state, env);
    env.put_extension(state);
    r
}

/// Makes `selector` the environment's RL selector.
pub fn set_selector(env: &mut Environment, selector: Box<dyn Selector>) {
    with_state(env, |s, _| {
        s.selector = Some(selector);
        // Spaces are checked against the new selector on next use.
        s.spaces = None;
        s.observer = None;
    });
}

/// The episode's state (score, decisions, ended) after a run.
pub fn episode(env: &mut Environment) -> Episode {
    with_state(env, |s, e| {
        s.sync(e);
        s.episode.clone()
    })
}

/// Ends the current episode if the domain did not (a run that stopped by itself).
pub fn finish_episode(env: &mut Environment) {
    with_state(env, |s, e| s.end_episode(e, false));
}

impl RlState {
    /// The active selector's policy, when it is a loaded policy.
    pub fn policy(&self) -> Option<Arc<Policy>> {
        self.selector.as_ref()?.policy()
    }
}
