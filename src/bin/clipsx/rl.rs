//! `clipsx spaces`, `train` and `eval`, and `run --selector rl --policy`: the command-line
//! side of clipsx-rl.

use clipsx_rl::select::{set_selector, with_state, PolicySelector};
use clipsx_rl::Policy;
use clipsx_runtime::Environment;
use std::process::ExitCode;
use std::sync::Arc;

/// Loads `files` into a new environment (their output goes to the process's streams).
pub fn load(files: &[String]) -> Result<Environment, String> {
    let mut env = crate::console::environment();
    for path in files {
        match env.load_file(path, false) {
            Ok(true) => {}
            Ok(false) => {
                env.flush();
                return Err(format!("{path} did not load cleanly"));
            }
            Err(e) => return Err(format!("cannot read {path}: {e}")),
        }
    }
    Ok(env)
}

/// Makes the policy at `path` the environment's RL selector.
pub fn use_policy(env: &mut Environment, path: &str) -> Result<(), String> {
    let policy = Policy::load(std::path::Path::new(path))?;
    set_selector(env, Box::new(PolicySelector::new(Arc::new(policy))));
    // Check it against the domain's spaces now, to refuse a mismatch before running.
    with_state(env, |s, e| s.spaces(e).map(|_| ()))
        .map_err(|e| format!("the policy {path} does not fit this domain: {e}"))
}

pub fn spaces(files: &[String]) -> ExitCode {
    let mut env = match load(files) {
        Ok(env) => env,
        Err(e) => {
            eprintln!("clipsx: {e}");
            return ExitCode::FAILURE;
        }
    };
    env.reset();
    let r = with_state(&mut env, |s, e| s.spaces(e));
    env.flush();
    match r {
        Ok(s) => {
            print!("{}", s.describe());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("clipsx: the RL spaces cannot be built: {e}");
            ExitCode::FAILURE
        }
    }
}

/// A factory of environments with `files` loaded quietly (for the training threads).
fn factory(files: &[String]) -> Arc<clipsx_rl::driver::Factory> {
    let files = files.to_vec();
    Arc::new(move || {
        let mut env = crate::console::environment();
        let errors = clipsx_runtime::router::SharedCapture::default();
        env.set_output(Box::new(errors.clone()));
        for path in &files {
            match env.load_file(path, false) {
                Ok(true) => {}
                Ok(false) => {
                    return Err(format!("{path} did not load cleanly:\n{}", errors.take()));
                }
                Err(e) => return Err(format!("cannot read {path}: {e}")),
            }
        }
        errors.take();
        Ok(env)
    })
}

/// `clipsx plot CSV [--out PNG]`: a training run's learning curve as a PNG.
pub fn plot(csv: &str, out: Option<&str>) -> ExitCode {
    let png = match out {
        Some(o) => std::path::PathBuf::from(o),
        None => std::path::Path::new(csv).with_extension("png"),
    };
    let drawn = std::fs::read_to_string(csv)
        .map_err(|e| e.to_string())
        .and_then(|text| clipsx_rl::plot::curve_from_csv(&text))
        .and_then(|curve| clipsx_rl::plot::learning_curve(&curve, None, &png));
    match drawn {
        Ok(()) => {
            println!("wrote {}", png.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("clipsx plot: {csv}: {e}");
            ExitCode::FAILURE
        }
    }
}

pub fn train(files: &[String], config: clipsx_rl::train::TrainConfig) -> ExitCode {
    use std::io::Write;
    let total = config.total_steps;
    let mut last_line = 0usize;
    let mut progress = |p: &clipsx_rl::train::Progress| {
        let line = format!(
            "steps {:>9}/{total}  episodes {:>8}  mean score {:>8.3}  {:>8.0} steps/s  {:>6.1} s",
            p.steps, p.episodes, p.mean_score, p.steps_per_sec, p.seconds
        );
        let mut err = std::io::stderr();
        let _ = write!(
            err,
            "\r{line}{}",
            " ".repeat(last_line.saturating_sub(line.len()))
        );
        let _ = err.flush();
        last_line = line.len();
    };
    match clipsx_rl::train::train(&config, factory(files), &mut progress) {
        Ok((_, p)) => {
            eprintln!();
            println!(
                "trained {} steps ({} episodes) in {:.1} s, {:.0} steps/s; mean score of the last 100 episodes {:.3}",
                p.steps, p.episodes, p.seconds, p.steps_per_sec, p.mean_score
            );
            let base = config.out.display();
            println!("wrote {base}.safetensors, {base}.json, {base}.csv, {base}.png");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!();
            eprintln!("clipsx: training failed: {e}");
            ExitCode::FAILURE
        }
    }
}

pub fn eval(
    files: &[String],
    selectors: &str,
    policy: Option<&str>,
    games: Option<usize>,
    seed: Option<u32>,
    json: bool,
) -> ExitCode {
    let selectors: Vec<String> = selectors
        .split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect();
    let policy = match policy {
        Some(p) => match Policy::load(std::path::Path::new(p)) {
            Ok(p) => Some(Arc::new(p)),
            Err(e) => {
                eprintln!("clipsx: {e}");
                return ExitCode::FAILURE;
            }
        },
        None => None,
    };
    let factory = factory(files);
    // Without --seed: the domain's benchmark set if it has one (the first --games of it),
    // else seeds 1, 2, ...
    let benchmark = if seed.is_none() {
        match clipsx_rl::eval::benchmark_seeds(&*factory) {
            Ok(b) => b,
            Err(e) => {
                eprintln!("clipsx: {e}");
                return ExitCode::FAILURE;
            }
        }
    } else {
        None
    };
    let seeds: Vec<u32> = match benchmark {
        Some(b) => b.into_iter().take(games.unwrap_or(usize::MAX)).collect(),
        None => {
            let first = seed.unwrap_or(1);
            (0..games.unwrap_or(100))
                .map(|g| first.wrapping_add(g as u32))
                .collect()
        }
    };
    match clipsx_rl::eval::evaluate_seeds(&*factory, &selectors, policy, &seeds) {
        Ok(results) => {
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&clipsx_rl::eval::to_json(&results))
                        .unwrap_or_default()
                );
            } else {
                print!("{}", clipsx_rl::eval::table(&results));
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("clipsx: {e}");
            ExitCode::FAILURE
        }
    }
}
