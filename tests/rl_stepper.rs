//! The stepper (what the Python package's gymnasium environments drive): an episode stepped
//! decision by decision from outside plays the same game as `clipsx run` with the same
//! choices, is deterministic for a seed, refuses illegal actions, and batches auto-reset.

use clipsx::rl::driver::{play, Factory};
use clipsx::rl::select::{set_selector, PolicySelector};
use clipsx::rl::stepper::{Batch, Setup, Stepper};
use clipsx::rl::Policy;
use std::sync::Arc;

fn path(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

fn blocksworld() -> Arc<Factory> {
    let file = path("domains/blocksworld.clp");
    Arc::new(move || {
        let mut env = clipsx::Environment::new();
        env.set_output(Box::new(clipsx::runtime::router::Capture::default()));
        match env.load_file(&file, false) {
            Ok(true) => Ok(env),
            _ => Err("blocksworld did not load".into()),
        }
    })
}

fn policy() -> Policy {
    Policy::load(std::path::Path::new(&path("policies/blocksworld"))).unwrap()
}

/// Plays one episode choosing the policy's argmax: (actions, score).
fn play_argmax(s: &mut Stepper, p: &Policy, seed: u32) -> (Vec<usize>, f64) {
    let mut step = s.reset(Some(seed)).unwrap();
    let mut actions = Vec::new();
    let mut scratch = Default::default();
    while !step.done() {
        let a = p
            .predict(&step.obs, &step.mask, &mut scratch)
            .unwrap()
            .action;
        actions.push(a);
        step = s.step(a).unwrap();
    }
    assert_eq!(step.decisions as usize, actions.len());
    (actions, step.score)
}

#[test]
fn stepping_with_the_policy_plays_the_game_clipsx_run_plays() {
    let p = policy();
    let mut s = Stepper::new(blocksworld(), Setup::default()).unwrap();
    assert_eq!(s.spaces().hash, p.hash);
    let mut scores = Vec::new();
    for seed in [1, 4, 9] {
        let (actions, score) = play_argmax(&mut s, &p, seed);
        assert!(!actions.is_empty());
        // The same seed again: the same choices and score.
        assert_eq!(play_argmax(&mut s, &p, seed), (actions, score));
        let mut env = blocksworld()().unwrap();
        set_selector(&mut env, Box::new(PolicySelector::new(Arc::new(p.clone()))));
        let ep = play(&mut env, "rl", seed);
        assert_eq!(ep.score, score, "seed {seed}");
        scores.push(score);
    }
    assert!(scores.iter().any(|&x| x > 0.0), "{scores:?}");
}

#[test]
fn rewards_add_up_to_the_score_and_illegal_actions_are_refused() {
    let mut s = Stepper::new(blocksworld(), Setup::default()).unwrap();
    let mut step = s.reset(Some(2)).unwrap();
    assert_eq!(step.reward, 0.0);
    assert_eq!(step.obs.len(), s.spaces().obs_dim());
    let illegal = step.mask.iter().position(|m| !m).unwrap();
    let e = s.step(illegal).unwrap_err();
    assert!(e.contains("is not legal"), "{e}");
    let e = s.step(10_000).unwrap_err();
    assert!(e.contains("out of range"), "{e}");
    let mut total = 0.0;
    while !step.done() {
        let a = step.mask.iter().position(|m| *m).unwrap();
        step = s.step(a).unwrap();
        total += step.reward;
    }
    assert_eq!(total, step.score);
    assert!(step.mask.iter().all(|m| !m));
    let e = s.step(0).unwrap_err();
    assert!(e.contains("reset"), "{e}");
    // A reset in the middle of an episode starts the new one.
    let first = s.reset(Some(5)).unwrap();
    s.step(first.mask.iter().position(|m| *m).unwrap()).unwrap();
    assert_eq!(s.reset(Some(5)).unwrap(), first);
}

#[test]
fn a_globals_setup_changes_the_game() {
    let setup = Setup {
        globals: vec![("BW-TIME-BUDGET".into(), clipsx::Value::Float(1.0))],
        ..Default::default()
    };
    let mut short = Stepper::new(blocksworld(), setup).unwrap();
    let mut long = Stepper::new(blocksworld(), Setup::default()).unwrap();
    let p = policy();
    // One second is less than any tower takes: the episode ends before the first scores.
    let (_, s_short) = play_argmax(&mut short, &p, 3);
    let (_, s_long) = play_argmax(&mut long, &p, 3);
    assert_eq!(s_short, 0.0);
    assert!(s_long > 0.0, "{s_long}");
}

#[test]
fn a_batch_steps_every_engine_and_resets_those_that_finish() {
    let mut b = Batch::new(blocksworld(), Setup::default(), 3).unwrap();
    let first = b.reset(Some(10)).unwrap();
    assert_eq!(first.len(), 3);
    // Engine k plays seed 10 + k, as a single stepper would.
    let mut single = Stepper::new(blocksworld(), Setup::default()).unwrap();
    assert_eq!(single.reset(Some(11)).unwrap(), first[1]);
    let mut masks: Vec<Vec<bool>> = first.iter().map(|s| s.mask.clone()).collect();
    let mut finished = 0;
    for _ in 0..40 {
        let actions: Vec<usize> = masks
            .iter()
            .map(|m| m.iter().position(|x| *x).unwrap())
            .collect();
        let out = b.step(&actions).unwrap();
        for (k, o) in out.iter().enumerate() {
            match &o.next {
                Some(next) => {
                    assert!(o.step.done());
                    assert_eq!(next.decisions, 0);
                    finished += 1;
                    masks[k] = next.mask.clone();
                }
                None => masks[k] = o.step.mask.clone(),
            }
        }
    }
    assert!(finished >= 3, "{finished}");
    let e = b.step(&[0]).err().unwrap();
    assert!(e.contains("1 actions for 3"), "{e}");
}
