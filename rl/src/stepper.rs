//! Stepping a domain one decision at a time, for hosts that choose the actions themselves
//! (gymnasium's `reset`/`step` in the Python package). A decision is a call of
//! `(rl-select-goal)` inside a rule's actions, so the engine cannot return to the host
//! there: each [`Stepper`] runs its engine on a thread of its own, playing episodes through
//! [`crate::driver`] as `clipsx run` and `clipsx train` do, with a selector that hands each
//! decision (observation, mask, reward since the last one) to the host and waits for the
//! action. [`Batch`] steps several at once: their threads run in parallel.

use crate::driver::{begin, check_selector, Factory, Quiet};
use crate::observe::Decision;
use crate::rng::Rng;
use crate::select::{episode, finish_episode, set_selector, with_state, Choice, Selector};
use crate::spaces::Spaces;
use clipsx_runtime::{Environment, Value};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// What a host sets up in each episode, after the reset and before the run.
#[derive(Clone, Debug, Default)]
pub struct Setup {
    /// Defglobals to set (`?*NAME*` = value), e.g. a domain's time budget.
    pub globals: Vec<(String, Value)>,
    /// The label of the engine's error lines on the process's standard error.
    pub label: String,
}

/// What the host sees after a reset or a step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Step {
    pub obs: Vec<f32>,
    /// The legal actions now (all false at the end of an episode).
    pub mask: Vec<bool>,
    /// The rewards reported since the previous decision (0 after a reset).
    pub reward: f64,
    /// The domain finished the episode (`(rl-episode-end)`, or the run stopped by itself).
    pub terminated: bool,
    /// The domain cut the episode short (`(rl-episode-end truncated)`).
    pub truncated: bool,
    /// The episode's score (every reward since the reset) and decisions so far.
    pub score: f64,
    pub decisions: u64,
    /// The seed the episode was played with.
    pub seed: u32,
}

impl Step {
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}

/// How many episodes in a row may end without a decision before a reset gives up (each is
/// replayed with the next seed).
pub const MAX_EMPTY_EPISODES: u32 = 100;

enum Cmd {
    Reset(u32),
    Act(usize),
}

enum Event {
    Ready(Arc<Spaces>),
    Decision {
        obs: Vec<f32>,
        mask: Vec<bool>,
        reward: f64,
        decisions: u64,
        score: f64,
    },
    End {
        obs: Vec<f32>,
        reward: f64,
        truncated: bool,
        score: f64,
        decisions: u64,
    },
    Failed(String),
}

/// What the engine thread's loop and its selector share.
struct Link {
    rx: Receiver<Cmd>,
    /// Rewards since the last decision.
    reward: f64,
    truncated: bool,
    /// A reset the host asked for in the middle of an episode.
    next: Option<u32>,
    /// The host is gone.
    quit: bool,
    /// The run is being stopped: every further decision says Stop.
    stopping: bool,
    score: f64,
    decisions: u64,
}

struct HostSelector {
    tx: Sender<Event>,
    link: Arc<Mutex<Link>>,
    hash: u64,
}

fn lock(link: &Mutex<Link>) -> std::sync::MutexGuard<'_, Link> {
    // Only the engine thread locks it; a poisoned lock means that thread panicked.
    link.lock().unwrap_or_else(|e| e.into_inner())
}

impl Selector for HostSelector {
    fn name(&self) -> &'static str {
        "host"
    }
    fn check(&self, spaces: &Spaces) -> Result<(), String> {
        if spaces.hash == self.hash {
            Ok(())
        } else {
            Err(format!(
                "the spaces changed between episodes (schema hash {} after the first reset's {:016x}): an environment needs fixed spaces",
                spaces.hash_hex(),
                self.hash
            ))
        }
    }
    fn select(&mut self, d: &Decision) -> Result<Choice, String> {
        let mut l = lock(&self.link);
        if l.stopping {
            return Ok(Choice::Stop);
        }
        let reward = std::mem::take(&mut l.reward);
        let event = Event::Decision {
            obs: d.obs.clone(),
            mask: d.mask.clone(),
            reward,
            decisions: l.decisions,
            score: l.score,
        };
        if self.tx.send(event).is_err() {
            l.quit = true;
            l.stopping = true;
            return Ok(Choice::Stop);
        }
        match l.rx.recv() {
            Ok(Cmd::Act(a)) => {
                l.decisions += 1;
                Ok(Choice::Action(a))
            }
            Ok(Cmd::Reset(seed)) => {
                l.next = Some(seed);
                l.stopping = true;
                Ok(Choice::Stop)
            }
            Err(_) => {
                l.quit = true;
                l.stopping = true;
                Ok(Choice::Stop)
            }
        }
    }
    fn reward(&mut self, r: f64) {
        let mut l = lock(&self.link);
        l.reward += r;
        l.score += r;
    }
    fn episode_end(&mut self, truncated: Option<&[f32]>) {
        lock(&self.link).truncated = truncated.is_some();
    }
}

fn engine_thread(factory: Arc<Factory>, setup: Setup, tx: Sender<Event>, rx: Receiver<Cmd>) {
    let mut env = match factory() {
        Ok(env) => env,
        Err(e) => {
            let _ = tx.send(Event::Failed(e));
            return;
        }
    };
    env.set_output(Box::new(Quiet::new(setup.label.clone())));
    let spaces = check_selector(&env, "rl").and_then(|_| {
        env.reset();
        with_state(&mut env, |s, e| s.spaces(e))
    });
    let spaces = match spaces {
        Ok(s) => s,
        Err(e) => {
            let _ = tx.send(Event::Failed(format!("the RL spaces: {e}")));
            return;
        }
    };
    let link = Arc::new(Mutex::new(Link {
        rx,
        reward: 0.0,
        truncated: false,
        next: None,
        quit: false,
        stopping: false,
        score: 0.0,
        decisions: 0,
    }));
    let selector = HostSelector {
        tx: tx.clone(),
        link: link.clone(),
        hash: spaces.hash,
    };
    set_selector(&mut env, Box::new(selector));
    if tx.send(Event::Ready(spaces)).is_err() {
        return;
    }
    loop {
        let next = lock(&link).next.take();
        let seed = match next {
            Some(seed) => seed,
            None => match lock(&link).rx.recv() {
                Ok(Cmd::Reset(seed)) => seed,
                Ok(Cmd::Act(_)) => {
                    let _ = tx.send(Event::Failed("an action outside an episode".into()));
                    continue;
                }
                Err(_) => return,
            },
        };
        {
            let mut l = lock(&link);
            l.reward = 0.0;
            l.score = 0.0;
            l.decisions = 0;
            l.truncated = false;
            l.stopping = false;
        }
        play_episode(&mut env, &setup, seed);
        let (quit, restarted) = {
            let l = lock(&link);
            (l.quit, l.next.is_some())
        };
        if quit {
            return;
        }
        if restarted {
            continue;
        }
        let event = match with_state(&mut env, |s, e| {
            s.observe(e, None).map(|_| s.decision.obs.clone())
        }) {
            Err(e) => Event::Failed(format!("the RL spaces: {e}")),
            Ok(obs) => {
                let ep = episode(&mut env);
                let mut l = lock(&link);
                Event::End {
                    obs,
                    reward: std::mem::take(&mut l.reward),
                    truncated: l.truncated,
                    score: ep.score,
                    decisions: ep.decisions,
                }
            }
        };
        if tx.send(event).is_err() {
            return;
        }
    }
}

/// One episode: the driver's start, the host's globals, the run, the end.
fn play_episode(env: &mut Environment, setup: &Setup, seed: u32) {
    begin(env, "rl", seed);
    for (name, value) in &setup.globals {
        env.set_global(name, value.clone());
    }
    env.run(None);
    finish_episode(env);
}

/// Where a stepper is in its episode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// No episode yet, or the last one ended: only a reset is possible.
    Idle,
    /// Waiting for the host's action.
    Deciding,
    /// A command is on its way; the answer has not been read.
    Waiting,
    /// The engine thread failed or stopped: the stepper is unusable.
    Broken,
}

/// One engine, stepped decision by decision.
pub struct Stepper {
    tx: Option<Sender<Cmd>>,
    rx: Receiver<Event>,
    thread: Option<JoinHandle<()>>,
    spaces: Arc<Spaces>,
    phase: Phase,
    mask: Vec<bool>,
    /// The seeds of the episodes after the first of a reset (and of replays).
    seeds: Rng,
    seed: u32,
}

/// A stepper whose engine thread is starting (loading the domain).
pub struct Starting {
    tx: Sender<Cmd>,
    rx: Receiver<Event>,
    thread: JoinHandle<()>,
}

impl Starting {
    /// Waits until the engine has loaded the domain and built its spaces.
    pub fn wait(self) -> Result<Stepper, String> {
        let spaces = match self.rx.recv() {
            Ok(Event::Ready(s)) => s,
            Ok(Event::Failed(e)) => {
                let _ = self.thread.join();
                return Err(e);
            }
            _ => {
                let _ = self.thread.join();
                return Err("the engine thread stopped while loading the domain".into());
            }
        };
        Ok(Stepper {
            tx: Some(self.tx),
            rx: self.rx,
            thread: Some(self.thread),
            spaces,
            phase: Phase::Idle,
            mask: Vec::new(),
            seeds: Rng::new(0),
            seed: 0,
        })
    }
}

impl Stepper {
    /// Starts an engine made by `factory` on its own thread; see [`Starting::wait`].
    pub fn start(factory: Arc<Factory>, setup: Setup) -> Result<Starting, String> {
        let (ctx, crx) = channel();
        let (etx, erx) = channel();
        let thread = std::thread::Builder::new()
            .name(format!("clipsx-stepper {}", setup.label))
            .spawn(move || engine_thread(factory, setup, etx, crx))
            .map_err(|e| format!("cannot start the engine thread: {e}"))?;
        Ok(Starting {
            tx: ctx,
            rx: erx,
            thread,
        })
    }

    /// [`Stepper::start`] and wait.
    pub fn new(factory: Arc<Factory>, setup: Setup) -> Result<Stepper, String> {
        Stepper::start(factory, setup)?.wait()
    }

    /// The observation and action spaces (fixed for the stepper's life).
    pub fn spaces(&self) -> &Arc<Spaces> {
        &self.spaces
    }

    /// The legal actions of the decision the engine waits at (empty when none).
    pub fn mask(&self) -> &[bool] {
        &self.mask
    }

    /// Whether the engine waits for an action.
    pub fn deciding(&self) -> bool {
        self.phase == Phase::Deciding
    }

    fn send(&mut self, cmd: Cmd) -> Result<(), String> {
        let sent = self.tx.as_ref().is_some_and(|tx| tx.send(cmd).is_ok());
        if sent {
            self.phase = Phase::Waiting;
            Ok(())
        } else {
            self.phase = Phase::Broken;
            Err("the engine thread has stopped".into())
        }
    }

    /// Starts a new episode played with `seed` (the one `clipsx run --seed` takes); later
    /// resets without a seed, and replays of episodes that end before their first
    /// decision, take seeds drawn from it. Answer with [`Stepper::wait_reset`].
    pub fn send_reset(&mut self, seed: Option<u32>) -> Result<(), String> {
        if self.phase == Phase::Broken || self.phase == Phase::Waiting {
            return Err(self.unusable());
        }
        let seed = match seed {
            Some(s) => {
                self.seeds = Rng::new(s as u64);
                s
            }
            None => self.seeds.next_u64() as u32,
        };
        self.seed = seed;
        self.send(Cmd::Reset(seed))
    }

    /// The first decision of the episode a reset started.
    pub fn wait_reset(&mut self) -> Result<Step, String> {
        for _ in 0..MAX_EMPTY_EPISODES {
            let step = self.wait_step()?;
            if !step.done() {
                return Ok(step);
            }
            // The episode ended before its first decision: the next seed.
            self.send_reset(None)?;
        }
        self.phase = Phase::Broken;
        Err(format!(
            "{MAX_EMPTY_EPISODES} episodes in a row ended before their first (rl-select-goal) decision: does the domain select goals with the rl selector?"
        ))
    }

    pub fn reset(&mut self, seed: Option<u32>) -> Result<Step, String> {
        self.send_reset(seed)?;
        self.wait_reset()
    }

    /// Sends the action for the decision the engine waits at; answer with
    /// [`Stepper::wait_step`]. An action that is not legal is refused here.
    pub fn send_step(&mut self, action: usize) -> Result<(), String> {
        self.check_action(action)?;
        self.send(Cmd::Act(action))
    }

    /// Whether `action` may be sent now.
    pub fn check_action(&self, action: usize) -> Result<(), String> {
        match self.phase {
            Phase::Deciding => {}
            Phase::Idle => return Err("the episode is over: reset before stepping".into()),
            _ => return Err(self.unusable()),
        }
        let n = self.spaces.n_actions();
        if action >= n {
            return Err(format!(
                "action {action} is out of range: there are {n} actions"
            ));
        }
        if !self.mask[action] {
            return Err(format!(
                "action {action} ({}) is not legal now (see action_masks())",
                self.spaces.actions[action]
            ));
        }
        Ok(())
    }

    /// The next decision, or the end of the episode.
    pub fn wait_step(&mut self) -> Result<Step, String> {
        if self.phase != Phase::Waiting {
            return Err("nothing was sent to wait for".into());
        }
        let event = self.rx.recv();
        let seed = self.seed;
        match event {
            Ok(Event::Decision {
                obs,
                mask,
                reward,
                decisions,
                score,
            }) => {
                self.phase = Phase::Deciding;
                self.mask = mask.clone();
                Ok(Step {
                    obs,
                    mask,
                    reward,
                    terminated: false,
                    truncated: false,
                    score,
                    decisions,
                    seed,
                })
            }
            Ok(Event::End {
                obs,
                reward,
                truncated,
                score,
                decisions,
            }) => {
                self.phase = Phase::Idle;
                self.mask = vec![false; self.spaces.n_actions()];
                Ok(Step {
                    obs,
                    mask: self.mask.clone(),
                    reward,
                    terminated: !truncated,
                    truncated,
                    score,
                    decisions,
                    seed,
                })
            }
            Ok(Event::Failed(e)) => {
                self.phase = Phase::Broken;
                Err(e)
            }
            Ok(Event::Ready(_)) | Err(_) => {
                self.phase = Phase::Broken;
                Err("the engine thread has stopped".into())
            }
        }
    }

    pub fn step(&mut self, action: usize) -> Result<Step, String> {
        self.send_step(action)?;
        self.wait_step()
    }

    fn unusable(&self) -> String {
        match self.phase {
            Phase::Waiting => "a step or reset is still being answered".into(),
            _ => "the environment failed earlier and cannot be used".into(),
        }
    }
}

impl Drop for Stepper {
    fn drop(&mut self) {
        // Closing the channel stops the engine: a waiting decision says Stop, an idle loop
        // returns.
        self.tx = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// What a batched step returns for each engine: its step and, when the episode ended, the
/// first decision of the next one (SB3's auto-reset).
pub struct BatchStep {
    /// The step that was taken (its `obs` is the final observation when it ended).
    pub step: Step,
    /// The first decision of the episode that started after it ended.
    pub next: Option<Step>,
}

/// N engines stepped together: each has its own thread, so they run in parallel.
pub struct Batch {
    pub steppers: Vec<Stepper>,
}

impl Batch {
    /// `n` engines made by `factory`, loading in parallel.
    pub fn new(factory: Arc<Factory>, setup: Setup, n: usize) -> Result<Batch, String> {
        if n == 0 {
            return Err("a batch needs at least one environment".into());
        }
        let starting: Result<Vec<Starting>, String> = (0..n)
            .map(|k| {
                let mut s = setup.clone();
                s.label = format!("env {k}");
                Stepper::start(factory.clone(), s)
            })
            .collect();
        let steppers: Result<Vec<Stepper>, String> =
            starting?.into_iter().map(Starting::wait).collect();
        Ok(Batch {
            steppers: steppers?,
        })
    }

    pub fn len(&self) -> usize {
        self.steppers.len()
    }

    pub fn is_empty(&self) -> bool {
        self.steppers.is_empty()
    }

    /// Resets every engine: engine `k` plays seed `seed + k` (as SB3's `VecEnv.seed`), or
    /// its next seed when `seed` is `None`.
    pub fn reset(&mut self, seed: Option<u32>) -> Result<Vec<Step>, String> {
        for (k, s) in self.steppers.iter_mut().enumerate() {
            s.send_reset(seed.map(|x| x.wrapping_add(k as u32)))?;
        }
        self.steppers.iter_mut().map(Stepper::wait_reset).collect()
    }

    /// One action per engine; engines whose episode ends are reset to their next seed.
    pub fn step(&mut self, actions: &[usize]) -> Result<Vec<BatchStep>, String> {
        if actions.len() != self.steppers.len() {
            return Err(format!(
                "{} actions for {} environments",
                actions.len(),
                self.steppers.len()
            ));
        }
        // Every action is checked before any is sent, so a refused batch changes nothing.
        for (k, (s, &a)) in self.steppers.iter().zip(actions).enumerate() {
            s.check_action(a)
                .map_err(|e| format!("environment {k}: {e}"))?;
        }
        for (s, &a) in self.steppers.iter_mut().zip(actions) {
            s.send_step(a)?;
        }
        let mut out = Vec::with_capacity(actions.len());
        for s in self.steppers.iter_mut() {
            let step = s.wait_step()?;
            if step.done() {
                s.send_reset(None)?;
            }
            out.push(BatchStep { step, next: None });
        }
        for (s, o) in self.steppers.iter_mut().zip(out.iter_mut()) {
            if o.step.done() {
                o.next = Some(s.wait_reset()?);
            }
        }
        Ok(out)
    }
}
