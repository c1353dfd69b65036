//! The CLIPS functions of RL goal selection:
//! `(rl-select-goal [candidates])`, `(rl-reward N)`, `(rl-episode-end)`, `(rl-score)`,
//! `(rl-spaces)`, `(rl-use-policy FILE [sample])`, `(rl-use-random [seed])`, `(rl-predict)`,
//! `(rl-train STEPS [ENVS [SEED]] [OPTION VALUE]...)`, `(rl-save-policy FILE)`.

use crate::facts::{fields, number};
use crate::policy::Policy;
use crate::rng::Rng;
use crate::select::{set_selector, with_state, Choice, PolicySelector, RandomSelector};
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::{ArgTypes, Args, Environment, Eval, Multifield, Registry, Types, Value};
use std::sync::Arc;

pub fn install(r: &mut Registry) {
    r.strict_typed(
        "rl-select-goal",
        Arity::between(0, 1),
        ArgTypes::all(Types::MULTIFIELD),
        rl_select_goal,
    )
    .doc("the id of the goal the active RL selector picks among the executable FORMULATED root goals in the action space (and among the candidates given), or FALSE");
    r.strict_typed(
        "rl-reward",
        Arity::exactly(1),
        ArgTypes::all(Types::NUMBER),
        rl_reward,
    )
    .doc("adds a reward to the current RL step and the episode's score; returns the score");
    r.strict_typed(
        "rl-episode-end",
        Arity::between(0, 1),
        ArgTypes::all(Types::SYMBOL),
        rl_episode_end,
    )
    .doc("ends the RL episode and halts the run; (rl-episode-end truncated): cut short by a limit, not finished; TRUE");
    r.strict("rl-score", Arity::exactly(0), |env, _| {
        Ok(Value::Float(crate::select::episode(env).score))
    })
    .doc("the sum of the rewards of this episode");
    r.strict("rl-spaces", Arity::exactly(0), rl_spaces)
        .doc("prints the observation and action spaces and their schema hash; TRUE, or FALSE if they cannot be built");
    r.strict_typed(
        "rl-use-policy",
        Arity::between(1, 2),
        ArgTypes {
            default: Types::LEXEME,
            each: &[Types::LEXEME, Types::INTEGER],
        },
        rl_use_policy,
    )
    .doc("loads a policy (policies/NAME.json + .safetensors) as the RL selector: argmax, or sampled with a seed");
    r.strict_typed(
        "rl-use-random",
        Arity::between(0, 1),
        ArgTypes::all(Types::INTEGER),
        rl_use_random,
    )
    .doc("makes the RL selector masked uniform random (seeded)");
    r.strict("rl-predict", Arity::exactly(0), rl_predict)
        .doc("what the loaded policy would pick now: (goal-id action probability), or FALSE");
    r.strict_typed(
        "rl-train",
        Arity::at_least(1),
        ArgTypes::all(Types::NUMBER.or(Types::SYMBOL)),
        rl_train,
    )
    .doc("(rl-train STEPS [ENVS [SEED]] [OPTION VALUE]...): trains a policy with masked PPO on engines loading this environment's files, makes it the RL selector; the mean score of the last 100 training episodes");
    r.strict_typed(
        "rl-save-policy",
        Arity::exactly(1),
        ArgTypes::all(Types::LEXEME),
        rl_save_policy,
    )
    .doc("writes the RL selector's policy to FILE.safetensors and FILE.json; TRUE");
}

fn fail(env: &mut Environment, id: ErrorId, function: &str, text: &str) -> clipsx_runtime::Unwind {
    env.error(id, format!("{function}: {text}"))
}

fn rl_select_goal(env: &mut Environment, args: &Args) -> Eval {
    let candidates = args.values.first().cloned();
    let mut stop = false;
    let r = with_state(env, |s, e| {
        s.observe(e, candidates.as_ref().map(fields))
            .map_err(|m| (ErrorId::CLIPSX_RL_SPACES, m))?;
        let Some(sel) = s.selector.as_mut() else {
            return Err((
                ErrorId::CLIPSX_RL_NO_SELECTOR,
                "there is no RL selector: load a policy (clipsx run --selector rl --policy FILE, or (rl-use-policy FILE)), use (rl-use-random), or train".to_string(),
            ));
        };
        if s.decision.legal() == 0 {
            return Ok(Value::boolean(false));
        }
        match sel.select(&s.decision) {
            Ok(Choice::Action(a)) => match s.decision.goal.get(a).cloned().flatten() {
                Some(id) if s.decision.mask[a] => {
                    s.episode.decisions += 1;
                    Ok(id)
                }
                _ => Err((
                    ErrorId::CLIPSX_RL_NO_SELECTOR,
                    format!(
                        "the {} selector chose action {a}, which is not legal",
                        sel.name()
                    ),
                )),
            },
            Ok(Choice::Decline) => Ok(Value::boolean(false)),
            Ok(Choice::Stop) => {
                stop = true;
                Ok(Value::boolean(false))
            }
            Err(m) => Err((ErrorId::CLIPSX_RL_NO_SELECTOR, m)),
        }
    });
    if stop {
        env.halt();
    }
    r.map_err(|(id, m)| fail(env, id, "rl-select-goal", &m))
}

fn rl_reward(env: &mut Environment, args: &Args) -> Eval {
    let r = number(args.get(0)).unwrap_or(0.0);
    if !r.is_finite() {
        return Err(fail(
            env,
            ErrorId::CLIPSX_RL_ARGUMENT,
            "rl-reward",
            "the reward must be a finite number",
        ));
    }
    let score = with_state(env, |s, e| {
        s.reward(e, r);
        s.episode.score
    });
    Ok(Value::Float(score))
}

fn rl_episode_end(env: &mut Environment, args: &Args) -> Eval {
    let truncated = match args.values.first().and_then(|v| v.lexeme()) {
        None => false,
        Some("truncated") => true,
        Some(other) => {
            return Err(fail(
                env,
                ErrorId::CLIPSX_RL_ARGUMENT,
                "rl-episode-end",
                &format!(
                    "the argument is truncated (a time limit cut the episode short), not {other}"
                ),
            ))
        }
    };
    with_state(env, |s, e| s.end_episode(e, truncated));
    env.halt();
    Ok(Value::boolean(true))
}

fn rl_spaces(env: &mut Environment, _: &Args) -> Eval {
    match with_state(env, |s, e| s.spaces(e)) {
        Ok(sp) => {
            let text = sp.describe();
            env.write("t", &text);
            Ok(Value::boolean(true))
        }
        Err(m) => Err(fail(env, ErrorId::CLIPSX_RL_SPACES, "rl-spaces", &m)),
    }
}

fn rl_use_policy(env: &mut Environment, args: &Args) -> Eval {
    let path = args.get(0).lexeme().unwrap_or("").to_string();
    let policy = match Policy::load(std::path::Path::new(&path)) {
        Ok(p) => Arc::new(p),
        Err(m) => return Err(fail(env, ErrorId::CLIPSX_RL_POLICY, "rl-use-policy", &m)),
    };
    let mut sel = PolicySelector::new(policy);
    if let Some(Value::Integer(seed)) = args.values.get(1) {
        sel.sample = Some(Rng::new(*seed as u64));
    }
    set_selector(env, Box::new(sel));
    Ok(Value::boolean(true))
}

fn rl_use_random(env: &mut Environment, args: &Args) -> Eval {
    let seed = match args.values.first() {
        Some(Value::Integer(s)) => *s as u64,
        _ => 0,
    };
    set_selector(
        env,
        Box::new(RandomSelector {
            rng: Rng::new(seed),
        }),
    );
    Ok(Value::boolean(true))
}

/// Observes now and asks the loaded policy, without choosing: for the console.
fn rl_predict(env: &mut Environment, _: &Args) -> Eval {
    let r = with_state(env, |s, e| -> Result<Value, String> {
        s.observe(e, None)?;
        let Some(policy) = s.policy() else {
            return Err("no policy is loaded (rl-use-policy FILE)".into());
        };
        let mut scratch = Default::default();
        let Some(p) = policy.predict(&s.decision.obs, &s.decision.mask, &mut scratch) else {
            return Ok(Value::boolean(false));
        };
        let goal = s.decision.goal[p.action]
            .clone()
            .unwrap_or(Value::boolean(false));
        Ok(Value::Multifield(Multifield::new(vec![
            goal,
            Value::symbol(&policy.actions[p.action]),
            Value::Float(p.probability as f64),
        ])))
    });
    r.map_err(|m| fail(env, ErrorId::CLIPSX_RL_POLICY, "rl-predict", &m))
}

/// Trains on engines that load what this environment loaded, then follows the policy.
fn rl_train(env: &mut Environment, args: &Args) -> Eval {
    let err = |env: &mut Environment, id, m: &str| Err(fail(env, id, "rl-train", m));
    let mut config = match crate::console::train_config(&args.values) {
        Ok(c) => c,
        Err(m) => return err(env, ErrorId::CLIPSX_RL_ARGUMENT, &m),
    };
    let factory = match crate::console::sibling_factory(env) {
        Ok(f) => f,
        Err(m) => return err(env, ErrorId::CLIPSX_RL_TRAINING, &m),
    };
    config.domain = crate::console::domain_name(env);
    config.interrupt = Some(env.interrupt_handle());
    // A progress line after each update, at most about ten in all.
    let per_update = (config.hyper.n_steps * config.envs) as u64;
    let updates = config.total_steps.div_ceil(per_update.max(1));
    let every = updates.div_ceil(10).max(1);
    let total = config.total_steps;
    let mut n = 0u64;
    let result = crate::train::train(&config, factory, &mut |p| {
        n += 1;
        if n % every == 0 && n < updates {
            env.write(
                "t",
                &format!(
                    "[rl-train] {} of {total} decisions, {} episodes, mean score {:.3}\n",
                    p.steps, p.episodes, p.mean_score
                ),
            );
        }
    });
    match result {
        Ok((policy, p)) => {
            env.write(
                "t",
                &format!(
                    "[rl-train] {} decisions, {} episodes on {} engine{}{}: mean score of the last 100 episodes {:.3}\n",
                    p.steps,
                    p.episodes,
                    config.envs,
                    if config.envs == 1 { "" } else { "s" },
                    if p.interrupted { " (interrupted)" } else { "" },
                    p.mean_score
                ),
            );
            set_selector(env, Box::new(PolicySelector::new(Arc::new(policy))));
            Ok(Value::Float(p.mean_score))
        }
        Err(m) => err(env, ErrorId::CLIPSX_RL_TRAINING, &m),
    }
}

/// Writes the active policy (loaded or trained) as FILE.safetensors + FILE.json.
fn rl_save_policy(env: &mut Environment, args: &Args) -> Eval {
    let path = args.get(0).lexeme().unwrap_or("").to_string();
    let Some(policy) = with_state(env, |s, _| s.policy()) else {
        return Err(fail(
            env,
            ErrorId::CLIPSX_RL_POLICY,
            "rl-save-policy",
            "there is no policy to save: train one with (rl-train STEPS) or load one with (rl-use-policy FILE)",
        ));
    };
    match policy.save(std::path::Path::new(&path)) {
        Ok(()) => Ok(Value::boolean(true)),
        Err(m) => Err(fail(env, ErrorId::CLIPSX_RL_POLICY, "rl-save-policy", &m)),
    }
}
