//! Training from the console: `(rl-train STEPS [ENVS [SEED]] [OPTION VALUE]...)` trains
//! with the same trainer as `clipsx train`, on engines that load the sources this
//! environment loaded (on worker threads, each with a copy of its function library), then
//! makes the policy this environment's RL selector, so `(rl-predict)` and `:goals` answer
//! with it; `(rl-save-policy FILE)` writes it.

use crate::driver::Factory;
use crate::train::TrainConfig;
use clipsx_runtime::router::SharedCapture;
use clipsx_runtime::{Environment, Value};
use std::sync::Arc;

/// The most engines `(rl-train)` starts.
pub const MAX_ENVS: i64 = 64;

/// The rollout length per engine when no `n-steps` is given: SB3's 2048, or less so that
/// one rollout of every engine is about the steps asked for (`(rl-train 500)` trains 500
/// decisions, not 2048).
pub fn default_n_steps(steps: u64, envs: usize) -> usize {
    (steps.div_ceil(envs.max(1) as u64) as usize).clamp(1, 2048)
}

/// Reads `(rl-train)`'s arguments into a training configuration (files are not written).
pub fn train_config(args: &[Value]) -> Result<TrainConfig, String> {
    let mut positional = Vec::new();
    let mut i = 0;
    while i < args.len() && positional.len() < 3 {
        match &args[i] {
            Value::Integer(n) => positional.push(*n),
            _ => break,
        }
        i += 1;
    }
    let Some(&steps) = positional.first() else {
        return Err(format!(
            "the first argument is the number of decisions to train (an integer), not {}",
            args.first().map(describe).unwrap_or_default()
        ));
    };
    if steps < 1 {
        return Err(format!(
            "the number of decisions to train must be at least 1, not {steps}"
        ));
    }
    let envs = positional.get(1).copied().unwrap_or(1);
    if !(1..=MAX_ENVS).contains(&envs) {
        return Err(format!(
            "the number of engines must be between 1 and {MAX_ENVS}, not {envs}"
        ));
    }
    let seed = positional.get(2).copied().unwrap_or(0);
    let mut config = TrainConfig {
        total_steps: steps as u64,
        envs: envs as usize,
        seed: seed as u64,
        checkpoint_every: 0,
        write_files: false,
        ..Default::default()
    };
    let mut n_steps = None;
    while i < args.len() {
        let Some(name) = args[i]
            .lexeme()
            .filter(|_| matches!(args[i], Value::Symbol(_)))
        else {
            return Err(format!(
                "expected an option name (n-steps, batch-size, epochs, learning-rate, ent-coef, reward-scale) after the steps, engines and seed, not {}",
                describe(&args[i])
            ));
        };
        let Some(value) = args.get(i + 1) else {
            return Err(format!("the option {name} needs a value"));
        };
        let number = match value {
            Value::Integer(n) => *n as f64,
            Value::Float(x) => *x,
            other => {
                return Err(format!(
                    "the value of {name} must be a number, not {}",
                    describe(other)
                ))
            }
        };
        let count = || -> Result<usize, String> {
            match value {
                Value::Integer(n) if *n >= 1 => Ok(*n as usize),
                _ => Err(format!(
                    "the value of {name} must be an integer of at least 1, not {}",
                    describe(value)
                )),
            }
        };
        let positive = || -> Result<f64, String> {
            if number.is_finite() && number > 0.0 {
                Ok(number)
            } else {
                Err(format!(
                    "the value of {name} must be a positive number, not {}",
                    describe(value)
                ))
            }
        };
        let h = &mut config.hyper;
        match name {
            "n-steps" => n_steps = Some(count()?),
            "batch-size" => h.batch_size = count()?,
            "epochs" => h.n_epochs = count()?,
            "learning-rate" => h.learning_rate = positive()? as f32,
            "reward-scale" => h.reward_scale = positive()? as f32,
            "ent-coef" => {
                if !(number.is_finite() && number >= 0.0) {
                    return Err(format!(
                        "the value of ent-coef must be a number of at least 0, not {}",
                        describe(value)
                    ));
                }
                h.ent_coef = number as f32
            }
            other => {
                return Err(format!(
                    "unknown option {other}: the options are n-steps, batch-size, epochs, learning-rate, ent-coef and reward-scale"
                ))
            }
        }
        i += 2;
    }
    config.hyper.n_steps =
        n_steps.unwrap_or_else(|| default_n_steps(config.total_steps, config.envs));
    Ok(config)
}

fn describe(v: &Value) -> String {
    v.listing_form().to_string()
}

/// Engines for training: each a [`Environment::sibling`] of `env` into which the sources
/// `env` loaded are loaded again, quietly (their load errors are the factory's error).
pub fn sibling_factory(env: &Environment) -> Result<Arc<Factory>, String> {
    let sources = env.loaded_sources().to_vec();
    if sources.is_empty() {
        return Err(
            "nothing is loaded in this environment: (load \"DOMAIN.clp\") first; the training engines load the same files"
                .into(),
        );
    }
    let make = env.sibling_maker();
    Ok(Arc::new(move || {
        let mut e = make();
        let errors = SharedCapture::default();
        e.set_output(Box::new(errors.clone()));
        for s in &sources {
            if !e.load_source(Arc::clone(s), false) {
                return Err(format!(
                    "{} did not load cleanly:\n{}",
                    s.name(),
                    errors.take()
                ));
            }
        }
        errors.take();
        Ok(e)
    }))
}

/// What the policy's record names as the domain: the loaded sources' names.
pub fn domain_name(env: &Environment) -> String {
    env.loaded_sources()
        .iter()
        .map(|s| s.name().to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sym(s: &str) -> Value {
        Value::symbol(s)
    }

    #[test]
    fn steps_engines_and_seed_are_positional_with_defaults() {
        let c = train_config(&[Value::Integer(500)]).unwrap();
        assert_eq!((c.total_steps, c.envs, c.seed), (500, 1, 0));
        assert_eq!(c.hyper.n_steps, 500, "one rollout of about the steps asked");
        assert!(!c.write_files);
        let c =
            train_config(&[Value::Integer(10_000), Value::Integer(2), Value::Integer(7)]).unwrap();
        assert_eq!((c.total_steps, c.envs, c.seed), (10_000, 2, 7));
        assert_eq!(c.hyper.n_steps, 2048, "SB3's rollout beyond 2 x 2048");
    }

    #[test]
    fn options_set_the_hyperparameters() {
        let c = train_config(&[
            Value::Integer(1000),
            Value::Integer(2),
            sym("n-steps"),
            Value::Integer(64),
            sym("learning-rate"),
            Value::Float(0.003),
            sym("epochs"),
            Value::Integer(4),
            sym("batch-size"),
            Value::Integer(32),
            sym("ent-coef"),
            Value::Integer(0),
            sym("reward-scale"),
            Value::Float(0.5),
        ])
        .unwrap();
        assert_eq!((c.envs, c.seed), (2, 0));
        assert_eq!(c.hyper.n_steps, 64);
        assert_eq!(c.hyper.batch_size, 32);
        assert_eq!(c.hyper.n_epochs, 4);
        assert!((c.hyper.learning_rate - 0.003).abs() < 1e-9);
        assert_eq!(c.hyper.reward_scale, 0.5);
    }

    #[test]
    fn bad_arguments_say_what_is_wrong() {
        let err = |args: &[Value]| train_config(args).unwrap_err();
        assert!(err(&[sym("many")]).contains("number of decisions"));
        assert!(err(&[Value::Integer(0)]).contains("at least 1, not 0"));
        assert!(err(&[Value::Integer(10), Value::Integer(0)]).contains("between 1 and 64"));
        assert!(err(&[Value::Integer(10), sym("n-steps")]).contains("needs a value"));
        assert!(err(&[Value::Integer(10), sym("speed"), Value::Integer(1)])
            .contains("unknown option speed"));
        assert!(err(&[Value::Integer(10), sym("epochs"), Value::Float(1.5)])
            .contains("integer of at least 1"));
        assert!(
            err(&[Value::Integer(10), sym("learning-rate"), Value::Integer(-1)])
                .contains("positive number")
        );
        assert!(err(&[Value::Integer(10), Value::Float(2.0)]).contains("option name"));
    }
}
