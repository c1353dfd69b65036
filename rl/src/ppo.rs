//! sb3-contrib MaskablePPO's update, step for step: GAE over the rollout, epochs of
//! shuffled minibatches, advantages normalised per minibatch (unbiased std), the clipped
//! surrogate, MSE value loss, entropy over legal actions, one backward pass, global
//! gradient-norm clipping and Adam (eps 1e-5). Defaults are MaskablePPO's.

use crate::nn::{masked, Linear};
use crate::policy::Policy;
use crate::rng::Rng;

#[derive(Clone, Debug, PartialEq)]
pub struct Hyper {
    pub learning_rate: f32,
    pub n_steps: usize,
    pub batch_size: usize,
    pub n_epochs: usize,
    pub gamma: f32,
    pub gae_lambda: f32,
    pub clip_range: f32,
    pub normalize_advantage: bool,
    pub ent_coef: f32,
    pub vf_coef: f32,
    pub max_grad_norm: f32,
    /// The trainer multiplies every reward by this before it enters the rollout (scores
    /// are reported unscaled); 1 is SB3's behaviour without a reward wrapper.
    pub reward_scale: f32,
}

impl Default for Hyper {
    fn default() -> Hyper {
        Hyper {
            learning_rate: 3e-4,
            n_steps: 2048,
            batch_size: 64,
            n_epochs: 10,
            gamma: 0.99,
            gae_lambda: 0.95,
            clip_range: 0.2,
            normalize_advantage: true,
            ent_coef: 0.0,
            vf_coef: 0.5,
            max_grad_norm: 0.5,
            reward_scale: 1.0,
        }
    }
}

impl Hyper {
    pub fn to_json(&self) -> serde_json::Value {
        // f32 settings as their shortest decimal form (0.2, not 0.20000000298).
        let f = |x: f32| x.to_string().parse::<f64>().unwrap_or(x as f64);
        serde_json::json!({
            "learning_rate": f(self.learning_rate), "n_steps": self.n_steps,
            "batch_size": self.batch_size, "n_epochs": self.n_epochs, "gamma": f(self.gamma),
            "gae_lambda": f(self.gae_lambda), "clip_range": f(self.clip_range),
            "normalize_advantage": self.normalize_advantage, "ent_coef": f(self.ent_coef),
            "vf_coef": f(self.vf_coef), "max_grad_norm": f(self.max_grad_norm),
            "reward_scale": f(self.reward_scale),
        })
    }
}

/// One environment's steps of a rollout.
#[derive(Clone, Debug, Default)]
pub struct Rollout {
    pub obs_dim: usize,
    pub n_actions: usize,
    pub obs: Vec<f32>,
    pub masks: Vec<bool>,
    pub actions: Vec<usize>,
    pub rewards: Vec<f32>,
    /// The step ended its episode.
    pub dones: Vec<bool>,
    pub values: Vec<f32>,
    pub logp: Vec<f32>,
    /// V of the observation after the last step (the bootstrap).
    pub last_value: f32,
}

impl Rollout {
    pub fn len(&self) -> usize {
        self.actions.len()
    }

    pub fn is_empty(&self) -> bool {
        self.actions.is_empty()
    }

    pub fn clear(&mut self) {
        self.obs.clear();
        self.masks.clear();
        self.actions.clear();
        self.rewards.clear();
        self.dones.clear();
        self.values.clear();
        self.logp.clear();
    }

    /// Advantages and returns by GAE(λ), as SB3's `compute_returns_and_advantage`.
    pub fn gae(&self, gamma: f32, lambda: f32) -> (Vec<f32>, Vec<f32>) {
        let n = self.len();
        let mut adv = vec![0.0f32; n];
        let mut last = 0.0f32;
        for t in (0..n).rev() {
            let non_terminal = if self.dones[t] { 0.0 } else { 1.0 };
            let next_value = if t + 1 == n {
                self.last_value
            } else {
                self.values[t + 1]
            };
            let delta = self.rewards[t] + gamma * next_value * non_terminal - self.values[t];
            last = delta + gamma * lambda * non_terminal * last;
            adv[t] = last;
        }
        let ret = adv.iter().zip(&self.values).map(|(a, v)| a + v).collect();
        (adv, ret)
    }
}

/// The samples of an update, all environments' rollouts together.
#[derive(Default)]
pub struct Samples {
    pub obs_dim: usize,
    pub n_actions: usize,
    pub obs: Vec<f32>,
    pub masks: Vec<bool>,
    pub actions: Vec<usize>,
    pub logp: Vec<f32>,
    pub advantages: Vec<f32>,
    pub returns: Vec<f32>,
}

impl Samples {
    pub fn from_rollouts(rollouts: &[Rollout], hyper: &Hyper) -> Samples {
        let mut s = Samples::default();
        for r in rollouts {
            s.obs_dim = r.obs_dim;
            s.n_actions = r.n_actions;
            let (adv, ret) = r.gae(hyper.gamma, hyper.gae_lambda);
            s.obs.extend_from_slice(&r.obs);
            s.masks.extend_from_slice(&r.masks);
            s.actions.extend_from_slice(&r.actions);
            s.logp.extend_from_slice(&r.logp);
            s.advantages.extend(adv);
            s.returns.extend(ret);
        }
        s
    }

    pub fn len(&self) -> usize {
        self.actions.len()
    }

    pub fn is_empty(&self) -> bool {
        self.actions.is_empty()
    }

    /// The samples at `idx`, in that order.
    pub fn select(&self, idx: &[usize]) -> Samples {
        let mut s = Samples {
            obs_dim: self.obs_dim,
            n_actions: self.n_actions,
            ..Samples::default()
        };
        for &i in idx {
            s.obs
                .extend_from_slice(&self.obs[i * self.obs_dim..(i + 1) * self.obs_dim]);
            s.masks
                .extend_from_slice(&self.masks[i * self.n_actions..(i + 1) * self.n_actions]);
            s.actions.push(self.actions[i]);
            s.logp.push(self.logp[i]);
            s.advantages.push(self.advantages[i]);
            s.returns.push(self.returns[i]);
        }
        s
    }
}

/// The gradients of every parameter, laid out as the policy's layers.
#[derive(Clone, Debug)]
pub struct Grads {
    pub actor: Vec<Linear>,
    pub critic: Vec<Linear>,
}

impl Grads {
    pub fn zeros(p: &Policy) -> Grads {
        Grads {
            actor: p.actor.zeros_like(),
            critic: p.critic.zeros_like(),
        }
    }

    fn slices(&mut self) -> Vec<&mut [f32]> {
        let mut v: Vec<&mut [f32]> = Vec::new();
        for l in self.actor.iter_mut().chain(self.critic.iter_mut()) {
            v.push(&mut l.w);
            v.push(&mut l.b);
        }
        v
    }

    /// torch's `clip_grad_norm_(params, max_norm)`: scales every gradient by
    /// min(1, max_norm / (norm + 1e-6)) where norm is the global L2 norm. Returns the norm.
    pub fn clip(&mut self, max_norm: f32) -> f32 {
        let mut sq = 0.0f64;
        for s in self.slices() {
            sq += s.iter().map(|g| (*g as f64) * (*g as f64)).sum::<f64>();
        }
        let norm = sq.sqrt() as f32;
        let coef = (max_norm / (norm + 1e-6)).min(1.0);
        for s in self.slices() {
            s.iter_mut().for_each(|g| *g *= coef);
        }
        norm
    }
}

fn param_slices(p: &mut Policy) -> Vec<&mut [f32]> {
    let mut v: Vec<&mut [f32]> = Vec::new();
    for l in p.actor.layers.iter_mut().chain(p.critic.layers.iter_mut()) {
        v.push(&mut l.w);
        v.push(&mut l.b);
    }
    v
}

/// torch.optim.Adam with betas (0.9, 0.999), no weight decay, eps as given (SB3: 1e-5).
#[derive(Clone, Debug)]
pub struct Adam {
    pub lr: f32,
    pub beta1: f32,
    pub beta2: f32,
    pub eps: f32,
    pub t: i32,
    m: Vec<Vec<f32>>,
    v: Vec<Vec<f32>>,
}

impl Adam {
    pub fn new(p: &mut Policy, lr: f32) -> Adam {
        let sizes: Vec<usize> = param_slices(p).iter().map(|s| s.len()).collect();
        Adam {
            lr,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-5,
            t: 0,
            m: sizes.iter().map(|&n| vec![0.0; n]).collect(),
            v: sizes.iter().map(|&n| vec![0.0; n]).collect(),
        }
    }

    pub fn step(&mut self, p: &mut Policy, g: &mut Grads) {
        self.t += 1;
        let bc1 = 1.0 - self.beta1.powi(self.t);
        let bc2 = 1.0 - self.beta2.powi(self.t);
        let step_size = self.lr / bc1;
        let bc2_sqrt = bc2.sqrt();
        let c = AdamStep {
            b1: self.beta1,
            b2: self.beta2,
            eps: self.eps,
            step_size,
            bc2_sqrt,
        };
        for (k, (ps, gs)) in param_slices(p).into_iter().zip(g.slices()).enumerate() {
            c.apply(ps, gs, &mut self.m[k], &mut self.v[k]);
        }
    }
}

/// The constants of one [`Adam::step`].
struct AdamStep {
    b1: f32,
    b2: f32,
    eps: f32,
    step_size: f32,
    bc2_sqrt: f32,
}

impl AdamStep {
    /// The step for the parameters `ps` with gradients `gs` and moments `m`, `v`; in the
    /// AVX2 build when the CPU has it (elementwise, so the same numbers: see
    /// [`crate::nn::avx2`]).
    fn apply(&self, ps: &mut [f32], gs: &[f32], m: &mut [f32], v: &mut [f32]) {
        #[cfg(target_arch = "x86_64")]
        if crate::nn::avx2() {
            #[target_feature(enable = "avx2")]
            unsafe fn build(
                c: &AdamStep,
                ps: &mut [f32],
                gs: &[f32],
                m: &mut [f32],
                v: &mut [f32],
            ) {
                c.apply_portable(ps, gs, m, v)
            }
            // SAFETY: the CPU has AVX2.
            return unsafe { build(self, ps, gs, m, v) };
        }
        self.apply_portable(ps, gs, m, v)
    }

    #[inline(always)]
    fn apply_portable(&self, ps: &mut [f32], gs: &[f32], m: &mut [f32], v: &mut [f32]) {
        let AdamStep {
            b1,
            b2,
            eps,
            step_size,
            bc2_sqrt,
        } = *self;
        // Zipped rather than indexed: without bounds checks the loop is vectorised (the
        // same IEEE operations on each element, so the same numbers).
        for (((p, &gi), m), v) in ps
            .iter_mut()
            .zip(gs.iter())
            .zip(m.iter_mut())
            .zip(v.iter_mut())
        {
            *m = b1 * *m + (1.0 - b1) * gi;
            *v = b2 * *v + (1.0 - b2) * gi * gi;
            let denom = v.sqrt() / bc2_sqrt + eps;
            *p -= step_size * *m / denom;
        }
    }
}

/// The losses and diagnostics of one minibatch (SB3's logged names).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Losses {
    pub policy_gradient_loss: f32,
    pub value_loss: f32,
    pub entropy_loss: f32,
    pub loss: f32,
    pub approx_kl: f32,
    pub clip_fraction: f32,
}

/// The new log-probabilities, entropies and values of a minibatch under `p`, and the loss
/// with its gradient (before clipping).
pub struct Evaluated {
    pub logp: Vec<f32>,
    pub entropy: Vec<f32>,
    pub values: Vec<f32>,
    pub losses: Losses,
    pub grads: Grads,
}

/// The actor's and the critic's forward pass over a minibatch, kept for their backward pass
/// (PPO and imitation differ only in the loss between the two).
pub(crate) struct Pass {
    actor: crate::nn::Trace,
    critic: crate::nn::Trace,
}

impl Pass {
    pub(crate) fn forward(p: &Policy, b: &Samples) -> Pass {
        let mut pass = Pass {
            actor: crate::nn::Trace::default(),
            critic: crate::nn::Trace::default(),
        };
        p.actor.forward(&b.obs, b.len(), &mut pass.actor);
        p.critic.forward(&b.obs, b.len(), &mut pass.critic);
        pass
    }

    /// The logits, `n_actions` per sample.
    pub(crate) fn logits<'t>(&'t self, p: &Policy) -> &'t [f32] {
        p.actor.output(&self.actor)
    }

    pub(crate) fn values<'t>(&'t self, p: &Policy) -> &'t [f32] {
        p.critic.output(&self.critic)
    }

    /// The gradients of a loss whose derivatives by the logits and values are given.
    pub(crate) fn backward(&self, p: &Policy, d_logits: &[f32], d_values: &[f32]) -> Grads {
        let mut grads = Grads::zeros(p);
        p.actor.backward(&self.actor, d_logits, &mut grads.actor);
        p.critic.backward(&self.critic, d_values, &mut grads.critic);
        grads
    }
}

/// `evaluate_actions` + the loss of `train()` + `backward()` for one minibatch.
pub fn evaluate(p: &Policy, b: &Samples, hyper: &Hyper) -> Evaluated {
    let n = b.len();
    let na = b.n_actions;
    let nf = n as f32;
    let pass = Pass::forward(p, b);
    let logits = pass.logits(p);
    let values = pass.values(p);

    // Advantages, normalised over the minibatch with the unbiased std (torch's default).
    let mut adv = b.advantages.clone();
    if hyper.normalize_advantage && n > 1 {
        let mean = adv.iter().sum::<f32>() / nf;
        let var = adv.iter().map(|a| (a - mean) * (a - mean)).sum::<f32>() / (nf - 1.0);
        let std = var.sqrt();
        adv.iter_mut().for_each(|a| *a = (*a - mean) / (std + 1e-8));
    }

    let mut d_logits = vec![0.0f32; n * na];
    let mut d_values = vec![0.0f32; n];
    let mut logp_new = Vec::with_capacity(n);
    let mut entropies = Vec::with_capacity(n);
    let mut l = Losses::default();
    let (lo, hi) = (1.0 - hyper.clip_range, 1.0 + hyper.clip_range);
    for i in 0..n {
        let mask = &b.masks[i * na..(i + 1) * na];
        let m = masked(&logits[i * na..(i + 1) * na], mask);
        let a = b.actions[i];
        let lp = m.logp[a];
        logp_new.push(lp);
        entropies.push(m.entropy);
        let log_ratio = lp - b.logp[i];
        let ratio = log_ratio.exp();
        let clipped = ratio.clamp(lo, hi);
        let (s1, s2) = (adv[i] * ratio, adv[i] * clipped);
        l.policy_gradient_loss += -s1.min(s2) / nf;
        l.approx_kl += ((ratio - 1.0) - log_ratio) / nf;
        if (ratio - 1.0).abs() > hyper.clip_range {
            l.clip_fraction += 1.0 / nf;
        }
        // d(min(s1, s2))/d ratio, with torch's tie rule (half to each side).
        let d_clip = if (lo..=hi).contains(&ratio) { 1.0 } else { 0.0 };
        let d_min_d_ratio = if s1 < s2 {
            adv[i]
        } else if s2 < s1 {
            adv[i] * d_clip
        } else {
            (adv[i] + adv[i] * d_clip) / 2.0
        };
        let d_lp = -(1.0 / nf) * d_min_d_ratio * ratio;
        // Entropy loss = -mean(H): d/dH_i = -ent_coef / n.
        let d_h = -hyper.ent_coef / nf;
        let row = &mut d_logits[i * na..(i + 1) * na];
        for k in 0..na {
            if !mask[k] {
                continue;
            }
            let pk = m.prob[k];
            let onehot = if k == a { 1.0 } else { 0.0 };
            row[k] = d_lp * (onehot - pk) + d_h * (-pk * (m.logp[k] + m.entropy));
        }
        let err = values[i] - b.returns[i];
        l.value_loss += err * err / nf;
        d_values[i] = hyper.vf_coef * 2.0 * err / nf;
    }
    l.entropy_loss = -entropies.iter().sum::<f32>() / nf;
    l.loss =
        l.policy_gradient_loss + hyper.ent_coef * l.entropy_loss + hyper.vf_coef * l.value_loss;
    let grads = pass.backward(p, &d_logits, &d_values);
    Evaluated {
        logp: logp_new,
        entropy: entropies,
        values: values.to_vec(),
        losses: l,
        grads,
    }
}

/// One PPO update over `samples`: `n_epochs` passes of shuffled minibatches (the last one
/// partial), each a gradient step. Returns the mean losses of the last epoch.
pub fn update(
    p: &mut Policy,
    adam: &mut Adam,
    samples: &Samples,
    hyper: &Hyper,
    rng: &mut Rng,
) -> Losses {
    minibatch_epochs(p, adam, samples, hyper, rng, |p, b| {
        let e = evaluate(p, b, hyper);
        (e.losses, e.grads)
    })
}

/// The loop of an update: `n_epochs` passes over `samples` in shuffled minibatches of
/// `batch_size` (the last one partial); for each, `step` gives the losses and gradients,
/// which are clipped to `max_grad_norm` and applied by `adam`. Returns the mean losses of
/// the last epoch. PPO and imitation share it; they differ only in `step`.
pub(crate) fn minibatch_epochs(
    p: &mut Policy,
    adam: &mut Adam,
    samples: &Samples,
    hyper: &Hyper,
    rng: &mut Rng,
    mut step: impl FnMut(&Policy, &Samples) -> (Losses, Grads),
) -> Losses {
    let mut mean = Losses::default();
    for _ in 0..hyper.n_epochs {
        mean = Losses::default();
        let perm = rng.permutation(samples.len());
        let batches: Vec<&[usize]> = perm.chunks(hyper.batch_size.max(1)).collect();
        let nb = batches.len() as f32;
        for idx in batches {
            let b = samples.select(idx);
            let (losses, mut grads) = step(p, &b);
            grads.clip(hyper.max_grad_norm);
            adam.step(p, &mut grads);
            mean.policy_gradient_loss += losses.policy_gradient_loss / nb;
            mean.value_loss += losses.value_loss / nb;
            mean.entropy_loss += losses.entropy_loss / nb;
            mean.loss += losses.loss / nb;
            mean.approx_kl += losses.approx_kl / nb;
            mean.clip_fraction += losses.clip_fraction / nb;
        }
    }
    mean
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Adam's step as dispatched (the AVX2 build on a CPU that has it) against its portable
    /// build: the same bits, over lengths that leave remainders.
    #[test]
    fn the_dispatched_adam_step_gives_the_bits_of_the_portable_one() {
        let mut rng = Rng::new(4);
        let c = AdamStep {
            b1: 0.9,
            b2: 0.999,
            eps: 1e-5,
            step_size: 3e-4 / 0.1,
            bc2_sqrt: 0.05,
        };
        for len in [1, 7, 8, 9, 31, 64, 67] {
            let mut r = |scale: f64| -> Vec<f32> {
                (0..len).map(|_| (rng.normal() * scale) as f32).collect()
            };
            let (p, g, m, v) = (r(1.0), r(0.1), r(0.01), r(0.001));
            let v: Vec<f32> = v.iter().map(|x| x.abs()).collect();
            let (mut p1, mut m1, mut v1) = (p.clone(), m.clone(), v.clone());
            let (mut p2, mut m2, mut v2) = (p, m, v);
            c.apply(&mut p1, &g, &mut m1, &mut v1);
            c.apply_portable(&mut p2, &g, &mut m2, &mut v2);
            let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&p1), bits(&p2), "length {len}: parameters");
            assert_eq!(bits(&m1), bits(&m2), "length {len}: first moments");
            assert_eq!(bits(&v1), bits(&v2), "length {len}: second moments");
        }
    }

    #[test]
    fn gae_stops_at_episode_ends_and_bootstraps_the_last_step() {
        let r = Rollout {
            rewards: vec![1.0, 0.0, 2.0],
            dones: vec![false, true, false],
            values: vec![0.5, 0.25, 1.0],
            last_value: 4.0,
            actions: vec![0, 0, 0],
            ..Rollout::default()
        };
        let (adv, ret) = r.gae(0.5, 1.0);
        // t=2: 2 + 0.5*4 - 1 = 3; t=1 (terminal): 0 - 0.25; t=0: 1 + 0.5*0.25 - 0.5 + 0.5*(-0.25).
        assert_eq!(adv[2], 3.0);
        assert_eq!(adv[1], -0.25);
        assert!((adv[0] - 0.5).abs() < 1e-6);
        assert!((ret[0] - 1.0).abs() < 1e-6);
    }
}
