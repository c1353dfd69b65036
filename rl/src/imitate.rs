//! Behaviour cloning, the warm start of `clipsx train --imitate N`: for its first N
//! decisions the trainer plays the teacher's choice (the library's priority selector, the
//! legal goal of highest `priority`: [`crate::observe::Decision::highest_priority`]) and
//! fits the policy to it: the actor by the masked cross-entropy of the teacher's action,
//! the critic by the same value loss as PPO (returns of the teacher's episodes by GAE), in
//! epochs of shuffled minibatches with gradient-norm clipping and Adam, as [`crate::ppo`]
//! does. PPO then goes on from that policy (and its critic), the usual "pretrain on
//! demonstrations, fine-tune by RL" recipe (e.g. the imitation library's BC, which SB3
//! points to for pretraining).

use crate::nn::masked;
use crate::policy::Policy;
use crate::ppo::{Adam, Grads, Hyper, Losses, Pass, Samples};
use crate::rng::Rng;

/// The imitation loss of one minibatch and its gradient: `policy_gradient_loss` holds the
/// cross-entropy -mean log π(teacher's action), `value_loss` the MSE of the values against
/// the returns, `loss` = cross-entropy + vf_coef · value loss; `approx_kl` the fraction of
/// samples whose argmax differs from the teacher's action (the disagreement).
pub fn evaluate(p: &Policy, b: &Samples, hyper: &Hyper) -> (Losses, Grads) {
    let n = b.len();
    let na = b.n_actions;
    let nf = n as f32;
    let pass = Pass::forward(p, b);
    let logits = pass.logits(p);
    let values = pass.values(p);
    let mut d_logits = vec![0.0f32; n * na];
    let mut d_values = vec![0.0f32; n];
    let mut l = Losses::default();
    for i in 0..n {
        let mask = &b.masks[i * na..(i + 1) * na];
        let row = &logits[i * na..(i + 1) * na];
        let m = masked(row, mask);
        let a = b.actions[i];
        l.policy_gradient_loss += -m.logp[a] / nf;
        l.entropy_loss += -m.entropy / nf;
        if crate::nn::argmax_masked(row, mask) != Some(a) {
            l.approx_kl += 1.0 / nf;
        }
        let d = &mut d_logits[i * na..(i + 1) * na];
        for k in 0..na {
            if mask[k] {
                let onehot = if k == a { 1.0 } else { 0.0 };
                d[k] = (m.prob[k] - onehot) / nf;
            }
        }
        let err = values[i] - b.returns[i];
        l.value_loss += err * err / nf;
        d_values[i] = hyper.vf_coef * 2.0 * err / nf;
    }
    l.loss = l.policy_gradient_loss + hyper.vf_coef * l.value_loss;
    (l, pass.backward(p, &d_logits, &d_values))
}

/// One imitation update over `samples` (the teacher's steps): `n_epochs` passes of
/// shuffled minibatches, each a clipped gradient step. Returns the mean losses of the last
/// epoch.
pub fn update(
    p: &mut Policy,
    adam: &mut Adam,
    samples: &Samples,
    hyper: &Hyper,
    rng: &mut Rng,
) -> Losses {
    crate::ppo::minibatch_epochs(p, adam, samples, hyper, rng, |p, b| evaluate(p, b, hyper))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Spaces;

    fn policy() -> Policy {
        let spaces = Spaces::from_names(
            vec!["a()".into(), "b()".into(), "c()".into()],
            vec!["X".into(), "Y".into(), "Z".into()],
        );
        Policy::new(&spaces, &[5], &[4], 3)
    }

    fn samples() -> Samples {
        Samples {
            obs_dim: 3,
            n_actions: 3,
            obs: vec![1.0, 0.0, 0.5, 0.0, 1.0, -0.5, 0.3, 0.3, 1.0],
            masks: vec![true, true, false, true, true, true, false, true, true],
            actions: vec![1, 0, 2],
            logp: vec![0.0; 3],
            advantages: vec![0.0; 3],
            returns: vec![1.0, -2.0, 0.5],
        }
    }

    fn loss(p: &Policy, b: &Samples, hyper: &Hyper) -> f64 {
        evaluate(p, b, hyper).0.loss as f64
    }

    #[test]
    fn the_gradient_is_the_loss_s_derivative() {
        let (p, b, hyper) = (policy(), samples(), Hyper::default());
        let (_, g) = evaluate(&p, &b, &hyper);
        let eps = 1e-3f32;
        // A weight of each tower's first and last layer, and a bias, by central differences.
        let probes: [(bool, usize, bool, usize); 4] = [
            (true, 0, true, 4),
            (true, 1, false, 2),
            (false, 0, true, 7),
            (false, 1, true, 1),
        ];
        for (actor, layer, weight, i) in probes {
            let analytic = {
                let ls = if actor { &g.actor } else { &g.critic };
                if weight {
                    ls[layer].w[i]
                } else {
                    ls[layer].b[i]
                }
            };
            let shifted = |delta: f32| {
                let mut q = p.clone();
                let mlp = if actor { &mut q.actor } else { &mut q.critic };
                let l = &mut mlp.layers[layer];
                if weight {
                    l.w[i] += delta
                } else {
                    l.b[i] += delta
                }
                loss(&q, &b, &hyper)
            };
            let numeric = (shifted(eps) - shifted(-eps)) / (2.0 * eps as f64);
            assert!(
                (numeric - analytic as f64).abs() < 1e-3,
                "actor {actor} layer {layer} weight {weight} {i}: {numeric} vs {analytic}"
            );
        }
    }

    #[test]
    fn updates_make_the_teacher_s_actions_the_policy_s_choice() {
        let (mut p, b) = (policy(), samples());
        let hyper = Hyper {
            n_epochs: 300,
            batch_size: 3,
            learning_rate: 1e-2,
            ..Hyper::default()
        };
        let mut adam = Adam::new(&mut p, hyper.learning_rate);
        let before = evaluate(&p, &b, &hyper).0;
        // A fresh policy's logits are near zero: about ln(legal) of cross-entropy.
        assert!(before.policy_gradient_loss > 0.6);
        let after = update(&mut p, &mut adam, &b, &hyper, &mut Rng::new(1));
        assert!(after.policy_gradient_loss < 0.05, "{after:?}");
        assert_eq!(after.approx_kl, 0.0, "the argmax is the teacher's action");
        assert!(after.value_loss < before.value_loss);
        let mut scratch = Default::default();
        for i in 0..b.len() {
            let obs = &b.obs[i * 3..(i + 1) * 3];
            let mask = &b.masks[i * 3..(i + 1) * 3];
            let pred = p.predict(obs, mask, &mut scratch).unwrap();
            assert_eq!(pred.action, b.actions[i]);
        }
    }
}
