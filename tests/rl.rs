//! RL goal selection end to end: training on the bandit domain learns, the policy files
//! round-trip, mismatched policies are refused, evaluation plays the same episodes.

use clipsx::rl::driver::Factory;
use clipsx::rl::eval::{benchmark_seeds, evaluate, evaluate_seeds};
use clipsx::rl::policy::with_ext;
use clipsx::rl::train::{train, TrainConfig};
use clipsx::rl::Policy;
use std::path::PathBuf;
use std::sync::Arc;

fn path(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

fn factory(source: String) -> Arc<Factory> {
    Arc::new(move || {
        let mut env = clipsx::Environment::new();
        env.set_output(Box::new(clipsx::runtime::router::Capture::default()));
        if env.load_str(&source) {
            Ok(env)
        } else {
            Err("the domain did not load".into())
        }
    })
}

fn bandit() -> String {
    std::fs::read_to_string(path("tests/rl/bandit.clp")).unwrap()
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("clipsx-rl-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn training_learns_the_bandit_and_writes_policy_csv_and_metadata() {
    let dir = out_dir("train");
    let mut config = TrainConfig {
        out: dir.join("bandit"),
        total_steps: 384,
        envs: 2,
        seed: 3,
        checkpoint_every: 1,
        domain: "bandit".into(),
        ..Default::default()
    };
    config.hyper.n_steps = 64;
    config.hyper.batch_size = 32;
    config.hyper.learning_rate = 3e-3;
    let mut updates = 0;
    let (policy, progress) = train(&config, factory(bandit()), &mut |_| updates += 1).unwrap();
    assert_eq!(progress.steps, 384);
    assert_eq!(updates, 3);
    // One decision per episode: as many episodes as steps (give or take the ones running).
    assert!(progress.episodes >= 380, "{progress:?}");
    let csv = std::fs::read_to_string(with_ext(&config.out, "csv")).unwrap();
    assert_eq!(csv.lines().count(), 4, "{csv}");
    assert!(csv.starts_with("steps,episodes,mean_score,"));
    let png = std::fs::read(with_ext(&config.out, "png")).unwrap();
    assert_eq!(
        &png[..8],
        b"\x89PNG\r\n\x1a\n",
        "the learning curve is a PNG"
    );
    let loaded = Policy::load(&config.out).unwrap();
    assert_eq!(loaded.actor, policy.actor);
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(with_ext(&config.out, "json")).unwrap())
            .unwrap();
    assert_eq!(meta["actions"][1], "PULL#arm#right");
    assert_eq!(meta["training"]["steps"], 384);
    assert_eq!(meta["net_arch"]["pi"], serde_json::json!([64, 64]));
    assert!(!dir.join("bandit.json.tmp").exists());

    // The trained policy pulls the hot arm; random does half the time.
    let results = evaluate(
        &*factory(bandit()),
        &["random".into(), "rl".into()],
        Some(Arc::new(loaded)),
        40,
        1,
    )
    .unwrap();
    assert_eq!(results[1].score.n, 40);
    assert_eq!(results[1].score.mean, 1.0, "{results:?}");
    assert!(results[0].score.mean < 0.8, "{results:?}");
    assert_eq!(results[1].decisions.mean, 1.0);

    // In the console: which goal the policy would pick now, and with what probability.
    let mut env = clipsx::Environment::new();
    let out = clipsx::runtime::router::SharedCapture::default();
    env.set_output(Box::new(out.clone()));
    assert!(env.load_str(&bandit()));
    env.reset();
    env.eval_str("(seed 1)");
    env.run(Some(1)); // bandit-start: the hot arm and the two goals
    let use_it = format!("(rl-use-policy \"{}\")", config.out.display());
    assert_eq!(env.eval_str(&use_it), Some(clipsx::Value::boolean(true)));
    let hot = env.eval_str(
        "(nth$ 1 (fact-slot-value (nth$ 1 (find-fact ((?f domain-fact)) TRUE)) param-values))",
    );
    let Some(clipsx::Value::Multifield(m)) = env.eval_str("(rl-predict)") else {
        panic!("rl-predict: {}", out.take());
    };
    let m = m.as_slice();
    let hot = hot.unwrap().lexeme().unwrap().to_string();
    assert_eq!(m[0].lexeme(), Some(format!("PULL-{hot}").as_str()));
    assert_eq!(m[1].lexeme(), Some(format!("PULL#arm#{hot}").as_str()));
    let clipsx::Value::Float(prob) = m[2] else {
        panic!("{m:?}")
    };
    assert!(prob > 0.5 && prob <= 1.0, "{prob}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_policy_for_other_spaces_is_refused_with_the_difference() {
    let dir = out_dir("mismatch");
    let spaces = {
        let mut env = (factory(bandit()))().unwrap();
        env.reset();
        clipsx::rl::select::with_state(&mut env, |s, e| s.spaces(e)).unwrap()
    };
    let p = Policy::new(&spaces, &[8], &[8], 1);
    p.save(&dir.join("p")).unwrap();
    // The same domain with a third arm.
    let three = bandit().replace(
        "(domain-object (name right) (type arm))",
        "(domain-object (name right) (type arm))\n  (domain-object (name middle) (type arm))",
    );
    let err = evaluate(
        &*factory(three),
        &["rl".into()],
        Some(Arc::new(Policy::load(&dir.join("p")).unwrap())),
        1,
        1,
    )
    .unwrap_err();
    assert!(err.contains("does not fit"), "{err}");
    assert!(err.contains("only in the domain: hot(middle)"), "{err}");
    assert!(err.contains("only in the domain: PULL#arm#middle"), "{err}");
    // Through the builtin: a CLIPS-style message, FALSE, no panic.
    let mut env = clipsx::Environment::new();
    let out = clipsx::runtime::router::SharedCapture::default();
    env.set_output(Box::new(out.clone()));
    assert!(env.load_str(&bandit().replace(
        "(domain-object (name right) (type arm))",
        "(domain-object (name right) (type arm))\n  (domain-object (name middle) (type arm))"
    )));
    env.reset();
    let call = format!("(rl-use-policy \"{}\")", dir.join("p").display());
    env.eval_str(&call);
    env.eval_str("(rl-select-goal)");
    let text = out.take();
    assert!(
        text.contains("[CLIPSX20] rl-select-goal: the policy's schema hash is"),
        "{text}"
    );
    // A truncated tensor file is refused as corrupt.
    let st = with_ext(&dir.join("p"), "safetensors");
    let bytes = std::fs::read(&st).unwrap();
    std::fs::write(&st, &bytes[..bytes.len() / 2]).unwrap();
    let err = Policy::load(&dir.join("p")).unwrap_err();
    assert!(err.contains("corrupt"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn evaluation_plays_the_same_seeded_episodes_for_every_selector() {
    let f = factory(bandit());
    let a = evaluate(&*f, &["random".into(), "central".into()], None, 20, 5).unwrap();
    let b = evaluate(&*f, &["random".into(), "central".into()], None, 20, 5).unwrap();
    assert_eq!(a[0].scores, b[0].scores);
    assert_eq!(a[1].scores, b[1].scores);
    // central (priority, first asserted) always pulls left: it scores where left is hot,
    // which the seed decides the same way for every selector.
    assert!(a[1].scores.iter().all(|s| *s == 0.0 || *s == 1.0));
    let err = evaluate(&*f, &["rl".into()], None, 1, 1).unwrap_err();
    assert!(err.contains("needs --policy"), "{err}");
    let err = evaluate(&*f, &["nosuch".into()], None, 1, 1).unwrap_err();
    assert!(err.contains("unknown selector"), "{err}");
}

#[test]
fn a_domains_benchmark_set_is_read_from_its_global() {
    let f = factory(format!(
        "{}\n(defglobal ?*BENCHMARK-SEEDS* = (create$ 5 6 7))",
        bandit()
    ));
    let seeds = benchmark_seeds(&*f).unwrap().unwrap();
    assert_eq!(seeds, vec![5, 6, 7]);
    let a = evaluate_seeds(&*f, &["random".into()], None, &seeds).unwrap();
    let b = evaluate(&*f, &["random".into()], None, 3, 5).unwrap();
    assert_eq!(a[0].scores, b[0].scores);
    let bad = factory(format!(
        "{}\n(defglobal ?*BENCHMARK-SEEDS* = (create$ 5 x))",
        bandit()
    ));
    let err = benchmark_seeds(&*bad).unwrap_err();
    assert!(err.contains("not a seed"), "{err}");
    assert_eq!(benchmark_seeds(&*factory(bandit())).unwrap(), None);
}

#[test]
fn a_reward_scale_that_is_not_positive_is_refused() {
    let mut config = TrainConfig {
        out: out_dir("scale").join("p"),
        total_steps: 8,
        ..Default::default()
    };
    config.hyper.reward_scale = 0.0;
    let err = train(&config, factory(bandit()), &mut |_| {}).unwrap_err();
    assert!(
        err.contains("--reward-scale must be a positive number"),
        "{err}"
    );
}

/// The bandit with priorities: the hot arm's goal has priority 1, the other 0, so the
/// priority selector always pulls the hot arm.
fn prioritised_bandit() -> String {
    let src = bandit().replace(
        "(assert (goal (id PULL-left) (class PULL) (mode FORMULATED) (is-executable TRUE)",
        "(assert (goal (id PULL-left) (class PULL) (mode FORMULATED) (is-executable TRUE) (priority (if (eq ?hot left) then 1 else 0))",
    );
    let src = src.replace(
        "(assert (goal (id PULL-right) (class PULL) (mode FORMULATED) (is-executable TRUE)",
        "(assert (goal (id PULL-right) (class PULL) (mode FORMULATED) (is-executable TRUE) (priority (if (eq ?hot right) then 1 else 0))",
    );
    assert_ne!(src, bandit());
    src
}

#[test]
fn imitation_learns_the_priority_selector_s_choice() {
    let dir = out_dir("imitate");
    let mut config = TrainConfig {
        out: dir.join("bandit"),
        total_steps: 256,
        imitate: 256,
        envs: 2,
        seed: 5,
        checkpoint_every: 0,
        ..Default::default()
    };
    config.hyper.n_steps = 64;
    config.hyper.batch_size = 32;
    config.hyper.learning_rate = 3e-3;
    let (policy, progress) = train(&config, factory(prioritised_bandit()), &mut |_| {}).unwrap();
    // Every imitation episode played the teacher's (the hot) arm.
    assert_eq!(progress.mean_score, 1.0, "{progress:?}");
    assert!(progress.losses.policy_gradient_loss < 0.2, "{progress:?}");
    assert_eq!(policy.training["imitation_steps"], 256);
    let results = evaluate(
        &*factory(prioritised_bandit()),
        &["rl".into()],
        Some(Arc::new(policy)),
        40,
        1,
    )
    .unwrap();
    assert_eq!(results[0].score.mean, 1.0, "{results:?}");
}

#[test]
fn training_starts_from_the_initial_policy_and_refuses_one_that_does_not_fit() {
    let dir = out_dir("init");
    let mut config = TrainConfig {
        out: dir.join("a"),
        total_steps: 64,
        envs: 1,
        seed: 6,
        checkpoint_every: 0,
        ..Default::default()
    };
    config.hyper.n_steps = 64;
    let (first, _) = train(&config, factory(bandit()), &mut |_| {}).unwrap();
    // With a learning rate of 0 the updates leave the weights as they came.
    config.out = dir.join("b");
    config.seed = 7;
    config.init = Some(first.clone());
    config.hyper.learning_rate = 0.0;
    let (second, _) = train(&config, factory(bandit()), &mut |_| {}).unwrap();
    assert_eq!(second.actor, first.actor);
    assert_eq!(second.critic, first.critic);
    let fresh = train(
        &TrainConfig {
            init: None,
            ..config.clone()
        },
        factory(bandit()),
        &mut |_| {},
    )
    .unwrap()
    .0;
    assert_ne!(fresh.actor, first.actor, "seed 7 alone starts elsewhere");
    // A policy of other spaces is refused.
    let other = Policy::new(
        &clipsx::rl::Spaces::from_names(vec!["x()".into()], vec!["Y".into()]),
        &[4],
        &[4],
        1,
    );
    config.init = Some(other);
    let err = train(&config, factory(bandit()), &mut |_| {}).unwrap_err();
    assert!(err.contains("the initial policy does not fit"), "{err}");
}

#[test]
fn an_interrupt_stops_training_with_the_last_update_s_policy_and_writes_nothing() {
    let dir = out_dir("interrupt");
    let handle = clipsx::runtime::InterruptHandle::default();
    let mut config = TrainConfig {
        out: dir.join("bandit"),
        total_steps: 100_000,
        envs: 2,
        seed: 3,
        write_files: false,
        interrupt: Some(handle.clone()),
        ..Default::default()
    };
    config.hyper.n_steps = 32;
    // Interrupted after the second update (as Ctrl-C in the console would be).
    let mut updates = 0;
    let (policy, p) = train(&config, factory(bandit()), &mut |_| {
        updates += 1;
        if updates == 2 {
            handle.interrupt();
        }
    })
    .unwrap();
    assert!(p.interrupted, "{p:?}");
    assert_eq!((updates, p.steps), (2, 128));
    assert_eq!(policy.training["steps"], 128);
    assert!(!dir.exists(), "nothing is written without write_files");
    // Interrupted before any rollout is complete: the initial policy, no update, promptly.
    let start = std::time::Instant::now();
    let (_, p) = train(&config, factory(bandit()), &mut |_| panic!("no update")).unwrap();
    assert!(p.interrupted && p.steps == 0, "{p:?}");
    assert!(start.elapsed().as_secs() < 10);
}
