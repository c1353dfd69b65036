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
