//! `clipsx train`: MaskablePPO with N engines on N threads. Each thread makes its own
//! environment (with the domain loaded), plays episodes through [`crate::driver::play`] with
//! the trainer as the RL selector and, once it has `n_steps` decisions, hands its rollout
//! to the learner and waits for the updated policy (SB3's synchronous VecEnv rollout).
//! The learner runs the PPO update, writes the CSV learning curve and atomic checkpoints.
//! Two warm starts: `init` (a saved policy to go on from) and `imitate` (the first
//! decisions follow the priority selector and are learnt by behaviour cloning,
//! [`crate::imitate`]).

use crate::driver::{play, Factory};
use crate::nn::masked;
use crate::observe::Decision;
use crate::policy::{with_ext, write_atomic, Policy};
use crate::ppo::{update, Adam, Hyper, Losses, Rollout, Samples};
use crate::rng::Rng;
use crate::select::{set_selector, with_state, Choice, Selector};
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError, Sender};
use std::sync::Arc;
use std::time::Instant;

#[derive(Clone, Debug)]
pub struct TrainConfig {
    /// The policy's base path (`policies/NAME`): NAME.safetensors, NAME.json, NAME.csv.
    pub out: PathBuf,
    pub total_steps: u64,
    pub envs: usize,
    pub seed: u64,
    pub hyper: Hyper,
    pub pi: Vec<usize>,
    pub vf: Vec<usize>,
    /// Write a checkpoint after every this many updates (0: only at the end).
    pub checkpoint_every: u64,
    /// What the JSON records as the domain.
    pub domain: String,
    /// Start from this policy (its weights; it must fit the domain's spaces) instead of a
    /// fresh one.
    pub init: Option<Policy>,
    /// The first this many decisions (of `total_steps`, rounded up to whole rollouts) play
    /// the priority selector's choice and train by behaviour cloning; then PPO.
    pub imitate: u64,
    /// In the imitation phase, the share of decisions (0-1) that play the policy's own
    /// choice (argmax) while still learning the teacher's label: DAgger's mixture, so the
    /// policy also learns what the teacher would do in the states its own mistakes lead
    /// to. 0: pure behaviour cloning.
    pub dagger: f64,
    /// Write the policy, CSV and learning curve to `out` (at checkpoints and at the end);
    /// false: only return the policy (`(rl-train)` in a console).
    pub write_files: bool,
    /// Stop when this is interrupted (the console's Ctrl-C): each engine at its next
    /// decision, the learner within 50 ms or after the update under way; the policy of the
    /// last update is returned, `Progress::interrupted` set.
    pub interrupt: Option<clipsx_runtime::InterruptHandle>,
}

impl Default for TrainConfig {
    fn default() -> TrainConfig {
        TrainConfig {
            out: PathBuf::from("policies/policy"),
            total_steps: 100_000,
            envs: 1,
            seed: 0,
            hyper: Hyper::default(),
            pi: vec![64, 64],
            vf: vec![64, 64],
            checkpoint_every: 10,
            domain: String::new(),
            init: None,
            imitate: 0,
            dagger: 0.0,
            write_files: true,
            interrupt: None,
        }
    }
}

/// The learner's state after each update, for the progress line.
#[derive(Clone, Debug, Default)]
pub struct Progress {
    pub steps: u64,
    pub episodes: u64,
    /// Mean score of the last 100 finished episodes (SB3's `ep_rew_mean`).
    pub mean_score: f64,
    pub steps_per_sec: f64,
    pub seconds: f64,
    pub losses: Losses,
    /// Training stopped early at the config's interrupt.
    pub interrupted: bool,
}

enum ToLearner {
    Rollout {
        env: usize,
        rollout: Box<Rollout>,
        scores: Vec<f64>,
    },
    Failed(String),
}

enum ToWorker {
    /// The policy of the next rollout, and whether it plays the teacher's choices.
    Policy(Arc<Policy>, bool),
    Stop,
}

/// The trainer's selector inside one worker's environment.
struct Collector {
    policy: Arc<Policy>,
    rng: Rng,
    n_steps: usize,
    buf: Box<Rollout>,
    tx: Sender<ToLearner>,
    rx: Receiver<ToWorker>,
    stop: Arc<AtomicBool>,
    /// A step of the running episode is in `buf` (rewards go to it).
    in_episode: bool,
    score: f64,
    scores: Vec<f64>,
    scratch: [Vec<f32>; 2],
    k: usize,
    gamma: f32,
    reward_scale: f32,
    /// Learn the priority selector's choice (imitation) instead of PPO's sample.
    teacher: bool,
    /// With `teacher`: the share of decisions that play the policy's argmax, not the
    /// teacher's choice (the step records the teacher's choice as its label).
    dagger: f64,
    /// The config's interrupt: once it stands, the next decision stops the episode.
    interrupt: Option<clipsx_runtime::InterruptHandle>,
}

impl Selector for Collector {
    fn name(&self) -> &'static str {
        "trainer"
    }
    fn check(&self, spaces: &crate::Spaces) -> Result<(), String> {
        self.policy.check(spaces)
    }
    fn select(&mut self, d: &Decision) -> Result<Choice, String> {
        if self.interrupt.as_ref().is_some_and(|i| i.is_interrupted()) {
            self.stop.store(true, Ordering::Relaxed);
        }
        if self.stop.load(Ordering::Relaxed) {
            return Ok(Choice::Stop);
        }
        if self.buf.len() >= self.n_steps {
            self.buf.last_value = self.policy.value(&d.obs, &mut self.scratch);
            let rollout = std::mem::take(&mut self.buf);
            let scores = std::mem::take(&mut self.scores);
            let _ = self.tx.send(ToLearner::Rollout {
                env: self.k,
                rollout,
                scores,
            });
            match self.rx.recv() {
                Ok(ToWorker::Policy(p, teacher)) => {
                    self.policy = p;
                    self.teacher = teacher;
                }
                Ok(ToWorker::Stop) | Err(_) => {
                    self.stop.store(true, Ordering::Relaxed);
                    return Ok(Choice::Stop);
                }
            }
            self.buf.obs_dim = self.policy.obs_dim();
            self.buf.n_actions = self.policy.n_actions();
            // Rewards still to come belong to the step about to be taken.
            self.in_episode = false;
        }
        let logits = self.policy.logits(&d.obs, &mut self.scratch);
        let m = masked(&logits, &d.mask);
        let (a, play) = if self.teacher {
            let own = self.dagger > 0.0 && self.rng.uniform() < self.dagger;
            let play = if own {
                crate::nn::argmax_masked(&logits, &d.mask)
            } else {
                d.highest_priority
            };
            (d.highest_priority, play)
        } else {
            let a = self.rng.categorical(&m.logp, &d.mask);
            (a, a)
        };
        let (Some(a), Some(play)) = (a, play) else {
            return Ok(Choice::Decline);
        };
        let value = self.policy.value(&d.obs, &mut self.scratch);
        let b = &mut self.buf;
        b.obs.extend_from_slice(&d.obs);
        b.masks.extend_from_slice(&d.mask);
        b.actions.push(a);
        b.rewards.push(0.0);
        b.dones.push(false);
        b.values.push(value);
        b.logp.push(m.logp[a]);
        self.in_episode = true;
        Ok(Choice::Action(play))
    }
    fn reward(&mut self, r: f64) {
        self.score += r;
        if self.in_episode {
            if let Some(last) = self.buf.rewards.last_mut() {
                *last += r as f32 * self.reward_scale;
            }
        }
    }
    fn episode_end(&mut self, truncated: Option<&[f32]>) {
        if self.in_episode {
            if let Some(last) = self.buf.dones.last_mut() {
                *last = true;
            }
            // SB3's time-limit bootstrap: reward += gamma * V(terminal observation).
            if let (Some(obs), Some(r)) = (truncated, self.buf.rewards.last_mut()) {
                *r += self.gamma * self.policy.value(obs, &mut self.scratch);
            }
        }
        self.in_episode = false;
        self.scores.push(self.score);
        self.score = 0.0;
    }
}

/// Every training game's seed has this bit set.
pub const TRAINING_SEEDS: u32 = 1 << 31;

/// How many episodes in a row may pass without a single decision before training gives up
/// (a domain whose goals never reach `(rl-select-goal)`).
const MAX_IDLE_EPISODES: u32 = 1000;

fn worker(
    k: usize,
    factory: Arc<Factory>,
    policy: Arc<Policy>,
    config: TrainConfig,
    tx: Sender<ToLearner>,
    rx: Receiver<ToWorker>,
) {
    let mut env = match factory() {
        Ok(env) => env,
        Err(e) => {
            let _ = tx.send(ToLearner::Failed(e));
            return;
        }
    };
    env.set_output(Box::new(crate::driver::Quiet::new(format!("env {k}"))));
    let stop = Arc::new(AtomicBool::new(false));
    let mut buf = Box::<Rollout>::default();
    buf.obs_dim = policy.obs_dim();
    buf.n_actions = policy.n_actions();
    let collector = Collector {
        policy,
        rng: Rng::new(
            config
                .seed
                .wrapping_mul(0x9e37_79b9)
                .wrapping_add(k as u64 * 2 + 1),
        ),
        n_steps: config.hyper.n_steps,
        buf,
        tx: tx.clone(),
        rx,
        stop: stop.clone(),
        in_episode: false,
        score: 0.0,
        scores: Vec::new(),
        scratch: Default::default(),
        k,
        gamma: config.hyper.gamma,
        reward_scale: config.hyper.reward_scale,
        teacher: config.imitate > 0,
        dagger: config.dagger,
        interrupt: config.interrupt.clone(),
    };
    set_selector(&mut env, Box::new(collector));
    let mut seeds = Rng::new(config.seed.wrapping_mul(31).wrapping_add(1000 + k as u64));
    let mut idle = 0;
    while !stop.load(Ordering::Relaxed) {
        // Training games are seeded at or above 2^31: evaluation's seeds (S + i) and the
        // domains' benchmark sets lie below, so training never plays them.
        let ep = play(&mut env, "rl", seeds.next_u64() as u32 | TRAINING_SEEDS);
        // A failure to build the spaces or a policy mismatch is an error of every episode.
        let error = with_state(&mut env, |s, e| s.spaces(e).err());
        if let Some(e) = error {
            let _ = tx.send(ToLearner::Failed(format!("env {k}: the RL spaces: {e}")));
            return;
        }
        if ep.decisions == 0 {
            idle += 1;
            if idle >= MAX_IDLE_EPISODES {
                let _ = tx.send(ToLearner::Failed(format!(
                    "env {k}: {MAX_IDLE_EPISODES} episodes in a row made no (rl-select-goal) decision: does the domain select goals with --selector rl?"
                )));
                return;
            }
        } else {
            idle = 0;
        }
    }
}

/// Trains a policy for the domain the factory loads; calls `progress` after every update.
pub fn train(
    config: &TrainConfig,
    factory: Arc<Factory>,
    progress: &mut dyn FnMut(&Progress),
) -> Result<(Policy, Progress), String> {
    let start = Instant::now();
    // The spaces, from a probe environment after a reset.
    let spaces = {
        let mut env = factory()?;
        env.set_output(Box::new(crate::driver::Quiet::new("probe")));
        crate::driver::check_selector(&env, "rl")?;
        env.reset();
        with_state(&mut env, |s, e| s.spaces(e))?
    };
    let hyper = &config.hyper;
    if config.envs == 0 || hyper.n_steps == 0 || hyper.batch_size == 0 || hyper.n_epochs == 0 {
        return Err("--envs, n_steps, batch_size and n_epochs must be at least 1".into());
    }
    if !(hyper.reward_scale.is_finite() && hyper.reward_scale > 0.0) {
        return Err(format!(
            "--reward-scale must be a positive number, not {}",
            hyper.reward_scale
        ));
    }
    let mut policy = match &config.init {
        Some(p) => {
            p.check(&spaces)
                .map_err(|e| format!("the initial policy does not fit the domain: {e}"))?;
            let mut p = p.clone();
            p.training = serde_json::Value::Null;
            p
        }
        None => Policy::new(&spaces, &config.pi, &config.vf, config.seed),
    };
    let mut adam = Adam::new(&mut policy, hyper.learning_rate);
    let mut rng = Rng::new(config.seed ^ 0x5eed);
    let csv_path = with_ext(&config.out, "csv");
    if let Some(dir) = config.out.parent().filter(|_| config.write_files) {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)
                .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        }
    }
    let mut csv = String::from(
        "steps,episodes,mean_score,seconds,steps_per_sec,policy_gradient_loss,value_loss,entropy_loss,approx_kl,clip_fraction\n",
    );

    let (tx, rx) = channel::<ToLearner>();
    let mut to_workers = Vec::new();
    let mut handles = Vec::new();
    let initial = Arc::new(policy.clone());
    for k in 0..config.envs {
        let (wtx, wrx) = channel::<ToWorker>();
        to_workers.push(wtx);
        let (factory, initial, config, tx) =
            (factory.clone(), initial.clone(), config.clone(), tx.clone());
        handles.push(std::thread::spawn(move || {
            worker(k, factory, initial, config, tx, wrx)
        }));
    }
    drop(tx);

    let stop_all = |to_workers: &[Sender<ToWorker>]| {
        for w in to_workers {
            let _ = w.send(ToWorker::Stop);
        }
    };
    let mut p = Progress::default();
    let mut recent: VecDeque<f64> = VecDeque::new();
    let mut updates = 0u64;
    let mut curve: Vec<(f64, f64)> = Vec::new();
    // Whether the rollouts being collected follow the teacher.
    let mut imitating = config.imitate > 0;
    let result = loop {
        let mut rollouts = Vec::with_capacity(config.envs);
        let mut failed = None;
        let interrupted = || {
            config
                .interrupt
                .as_ref()
                .is_some_and(|i| i.is_interrupted())
        };
        while rollouts.len() < config.envs {
            // With an interrupt to watch, wait in short steps (a worker that has handed
            // over its rollout waits for the learner, so its sender never closes).
            let message = match config.interrupt {
                None => rx.recv().ok(),
                Some(_) => loop {
                    match rx.recv_timeout(std::time::Duration::from_millis(50)) {
                        Ok(m) => break Some(m),
                        Err(_) if interrupted() => break None,
                        Err(RecvTimeoutError::Timeout) => continue,
                        Err(RecvTimeoutError::Disconnected) => break None,
                    }
                },
            };
            match message {
                Some(ToLearner::Rollout {
                    env,
                    rollout,
                    scores,
                }) => rollouts.push((env, *rollout, scores)),
                Some(ToLearner::Failed(e)) => {
                    failed = Some(e);
                    break;
                }
                None if interrupted() => {
                    p.interrupted = true;
                    break;
                }
                None => {
                    failed = Some("every training thread stopped".to_string());
                    break;
                }
            }
        }
        if let Some(e) = failed {
            break Err(e);
        }
        if p.interrupted {
            // The policy of the last update (or the initial one), as it stands.
            p.seconds = start.elapsed().as_secs_f64();
            policy.training = training_record(config, &p);
            break Ok(());
        }
        // In environment order, whichever finished first: the update and the learning
        // curve (the last 100 scores) are reproducible.
        rollouts.sort_by_key(|(k, _, _)| *k);
        let rollouts: Vec<Rollout> = rollouts
            .into_iter()
            .map(|(_, r, scores)| {
                for s in scores {
                    p.episodes += 1;
                    recent.push_back(s);
                    if recent.len() > 100 {
                        recent.pop_front();
                    }
                }
                r
            })
            .collect();
        p.steps += rollouts.iter().map(|r| r.len() as u64).sum::<u64>();
        let samples = Samples::from_rollouts(&rollouts, hyper);
        p.losses = if imitating {
            crate::imitate::update(&mut policy, &mut adam, &samples, hyper, &mut rng)
        } else {
            update(&mut policy, &mut adam, &samples, hyper, &mut rng)
        };
        updates += 1;
        p.seconds = start.elapsed().as_secs_f64();
        p.steps_per_sec = p.steps as f64 / p.seconds.max(1e-9);
        p.mean_score = if recent.is_empty() {
            0.0
        } else {
            recent.iter().sum::<f64>() / recent.len() as f64
        };
        csv += &format!(
            "{},{},{:.4},{:.3},{:.1},{},{},{},{},{}\n",
            p.steps,
            p.episodes,
            p.mean_score,
            p.seconds,
            p.steps_per_sec,
            p.losses.policy_gradient_loss,
            p.losses.value_loss,
            p.losses.entropy_loss,
            p.losses.approx_kl,
            p.losses.clip_fraction
        );
        curve.push((p.steps as f64, p.mean_score));
        progress(&p);
        p.interrupted = config
            .interrupt
            .as_ref()
            .is_some_and(|i| i.is_interrupted());
        let done = p.steps >= config.total_steps || p.interrupted;
        policy.training = training_record(config, &p);
        let checkpoint = config.checkpoint_every > 0 && updates % config.checkpoint_every == 0;
        if config.write_files && (done || checkpoint) {
            if let Err(e) = policy
                .save(&config.out)
                .and_then(|_| write_atomic(&csv_path, csv.as_bytes()))
                .and_then(|_| {
                    crate::plot::learning_curve(&curve, None, &with_ext(&config.out, "png"))
                })
            {
                break Err(e);
            }
        }
        if done {
            break Ok(());
        }
        imitating = p.steps < config.imitate;
        let shared = Arc::new(policy.clone());
        for w in &to_workers {
            let _ = w.send(ToWorker::Policy(shared.clone(), imitating));
        }
    };
    stop_all(&to_workers);
    for h in handles {
        let _ = h.join();
    }
    result.map(|_| (policy, p))
}

fn training_record(config: &TrainConfig, p: &Progress) -> serde_json::Value {
    serde_json::json!({
        "produced_by": format!("clipsx train (clipsx-rl {})", env!("CARGO_PKG_VERSION")),
        "domain": config.domain,
        "steps": p.steps,
        "episodes": p.episodes,
        "envs": config.envs,
        "seed": config.seed,
        "seconds": (p.seconds * 10.0).round() / 10.0,
        "mean_score_last_100": p.mean_score,
        "imitation_steps": config.imitate,
        "dagger": config.dagger,
        "init_from": config.init.as_ref().map(|p| p.training.clone()),
        "hyperparameters": config.hyper.to_json(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn collector(n_steps: usize) -> (Collector, Receiver<ToLearner>, Sender<ToWorker>) {
        let spaces = crate::Spaces::from_names(
            vec!["a()".into(), "b()".into()],
            vec!["X".into(), "Y".into()],
        );
        let policy = Arc::new(Policy::new(&spaces, &[4], &[4], 1));
        let (tx, rx) = channel();
        let (wtx, wrx) = channel();
        let mut buf = Box::<Rollout>::default();
        buf.obs_dim = 2;
        buf.n_actions = 2;
        let c = Collector {
            policy,
            rng: Rng::new(1),
            n_steps,
            buf,
            tx,
            rx: wrx,
            stop: Arc::new(AtomicBool::new(false)),
            in_episode: false,
            score: 0.0,
            scores: Vec::new(),
            scratch: Default::default(),
            k: 0,
            gamma: 0.9,
            reward_scale: 1.0,
            teacher: false,
            dagger: 0.0,
            interrupt: None,
        };
        (c, rx, wtx)
    }

    fn decision(obs: [f32; 2]) -> Decision {
        Decision {
            obs: obs.to_vec(),
            mask: vec![true, false],
            goal: vec![None, None],
            highest_priority: Some(0),
        }
    }

    #[test]
    fn rewards_go_to_the_last_step_and_episode_ends_mark_it_done() {
        let (mut c, _rx, _wtx) = collector(8);
        c.reward(5.0); // before the first decision: the score only
        assert!(matches!(
            c.select(&decision([1.0, 0.0])),
            Ok(Choice::Action(0))
        ));
        c.reward(2.0);
        c.reward(1.0);
        c.episode_end(None);
        assert_eq!(c.buf.rewards, vec![3.0]);
        assert_eq!(c.buf.dones, vec![true]);
        assert_eq!(c.scores, vec![8.0]);
        // A truncated end adds gamma * V(final observation) to the last reward.
        c.select(&decision([0.0, 1.0])).unwrap();
        c.reward(1.0);
        let v = c.policy.value(&[1.0, 1.0], &mut Default::default());
        c.episode_end(Some(&[1.0, 1.0]));
        assert!((c.buf.rewards[1] - (1.0 + 0.9 * v)).abs() < 1e-6);
        assert_eq!(c.buf.dones, vec![true, true]);
    }

    #[test]
    fn the_teacher_plays_the_highest_priority_action_and_records_it() {
        let (mut c, _rx, _wtx) = collector(8);
        c.teacher = true;
        let mut d = decision([1.0, 0.0]);
        d.mask = vec![true, true];
        d.highest_priority = Some(1);
        // Whatever the policy would sample, the step is the teacher's.
        for _ in 0..5 {
            assert!(matches!(c.select(&d), Ok(Choice::Action(1))));
        }
        assert_eq!(c.buf.actions, vec![1; 5]);
        d.mask = vec![false, false];
        d.highest_priority = None;
        assert!(matches!(c.select(&d), Ok(Choice::Decline)));
    }

    #[test]
    fn dagger_plays_the_policy_s_choice_but_learns_the_teacher_s() {
        let (mut c, _rx, _wtx) = collector(8);
        c.teacher = true;
        c.dagger = 1.0;
        let mut d = decision([1.0, 0.0]);
        d.mask = vec![true, true];
        let own =
            crate::nn::argmax_masked(&c.policy.logits(&d.obs, &mut Default::default()), &d.mask)
                .unwrap();
        d.highest_priority = Some(1 - own);
        assert!(matches!(c.select(&d), Ok(Choice::Action(a)) if a == own));
        assert_eq!(c.buf.actions, vec![1 - own], "the label is the teacher's");
    }

    #[test]
    fn a_full_rollout_is_handed_over_with_the_bootstrap_value() {
        let (mut c, rx, wtx) = collector(2);
        c.select(&decision([1.0, 0.0])).unwrap();
        c.select(&decision([0.0, 1.0])).unwrap();
        let p = c.policy.clone();
        wtx.send(ToWorker::Policy(p.clone(), false)).unwrap();
        // The third decision hands over the two steps, then is the new rollout's first.
        c.select(&decision([1.0, 1.0])).unwrap();
        let Ok(ToLearner::Rollout { rollout, .. }) = rx.try_recv() else {
            panic!("no rollout")
        };
        assert_eq!(rollout.len(), 2);
        assert_eq!(
            rollout.last_value,
            p.value(&[1.0, 1.0], &mut Default::default())
        );
        assert_eq!(c.buf.len(), 1);
        wtx.send(ToWorker::Stop).unwrap();
        c.select(&decision([1.0, 1.0])).unwrap();
        c.select(&decision([1.0, 1.0])).unwrap();
        assert!(matches!(c.select(&decision([1.0, 1.0])), Ok(Choice::Stop)));
    }
}
