//! The console: CLIPS's command-line flags, `clipsx run`, and the command loop.

use clipsx_lang::command::CommandSplitter;
use clipsx_lang::SourceFile;
use clipsx_runtime::load::PROMPT;
use clipsx_runtime::{BatchMode, Environment};
use std::io::{BufRead, IsTerminal};
use std::process::ExitCode;

/// One of the CLIPS console's start-up flags, in the order given.
pub enum Action {
    /// `-f FILE`: batch with echo.
    Batch(String),
    /// `-f2 FILE`: silent batch.
    BatchSilent(String),
    /// `-l FILE`: load.
    Load(String),
}

/// The console flags, if the command line is made of them (`clipsx -f2 x.clp -l y.clp`).
pub fn compat_flags(args: &[String]) -> Option<Vec<Action>> {
    if args.is_empty() || !matches!(args[0].as_str(), "-f" | "-f2" | "-l") {
        return None;
    }
    let mut actions = Vec::new();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let file = it.next()?.clone();
        actions.push(match flag.as_str() {
            "-f" => Action::Batch(file),
            "-f2" => Action::BatchSilent(file),
            "-l" => Action::Load(file),
            _ => return None,
        });
    }
    Some(actions)
}

pub fn environment() -> Environment {
    clipsx_stdlib::environment()
}

/// Runs the flags in order, then the command loop unless `(exit)` was called.
pub fn run_compat(actions: Vec<Action>) -> ExitCode {
    let mut env = environment();
    for action in actions {
        let (path, result) = match &action {
            Action::Batch(p) => (p, env.batch_file(p, BatchMode::Echo)),
            Action::BatchSilent(p) => (p, env.batch_file(p, BatchMode::Silent)),
            Action::Load(p) => (p, env.load_file(p, false).map(|_| ())),
        };
        if result.is_err() {
            env.flush();
            eprintln!("clipsx: cannot read {path}");
        }
        if let Some(code) = env.exit_code() {
            env.flush();
            return exit_code(code);
        }
    }
    console(&mut env)
}

/// `clipsx run`: load every file (as `load*`), then `(reset)` and `(run)`.
/// What `clipsx run` sets between the reset and the run.
pub struct RunOptions<'a> {
    /// `?*GOAL-SELECTOR*` of the goal-reasoning library.
    pub selector: Option<&'a str>,
    pub seed: Option<i64>,
    /// The policy `--selector rl` follows (`policies/NAME`, `.json` or `.safetensors`).
    pub policy: Option<&'a str>,
}

pub fn run_files(files: &[String], options: &RunOptions) -> ExitCode {
    let mut env = environment();
    let mut ok = true;
    for path in files {
        match env.load_file(path, false) {
            Ok(loaded) => ok &= loaded,
            Err(e) => {
                env.flush();
                eprintln!("clipsx: cannot read {path}: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    env.reset();
    if let Some(selector) = options.selector {
        if env.global("GOAL-SELECTOR").is_none() {
            env.flush();
            eprintln!("clipsx: --selector needs a goal-reasoning domain (one that does (require goal-reasoning))");
            return ExitCode::FAILURE;
        }
        // Every selector, the library's own included, is a deffunction goal-select-NAME.
        let known = env
            .visible_deffunction(&format!("goal-select-{selector}"))
            .is_some();
        if !known {
            env.flush();
            eprintln!(
                "clipsx: unknown selector {selector}: the selectors are priority (or central), random, and NAME for a deffunction goal-select-NAME"
            );
            return ExitCode::FAILURE;
        }
        env.set_global("GOAL-SELECTOR", clipsx_runtime::Value::symbol(selector));
        if selector == "rl" {
            let Some(path) = options.policy else {
                env.flush();
                eprintln!(
                    "clipsx: --selector rl needs --policy FILE (a policy trained by clipsx train)"
                );
                return ExitCode::FAILURE;
            };
            if let Err(e) = crate::rl::use_policy(&mut env, path) {
                env.flush();
                eprintln!("clipsx: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if options.policy.is_some() && options.selector != Some("rl") {
        env.flush();
        eprintln!("clipsx: --policy goes with --selector rl");
        return ExitCode::FAILURE;
    }
    if let Some(seed) = options.seed {
        env.rand = clipsx_runtime::random::CRand::new(seed as u32);
    }
    env.run(None);
    env.flush();
    if let Some(code) = env.exit_code() {
        return exit_code(code);
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// `clipsx repl`: the console, after loading `files`.
pub fn repl(files: &[String]) -> ExitCode {
    let mut env = environment();
    for path in files {
        if env.load_file(path, false).is_err() {
            eprintln!("clipsx: cannot read {path}");
        }
    }
    console(&mut env)
}

/// The REPL on a terminal; on piped input, the plain command loop, which reads exactly as
/// CLIPS's console does (only the first form of a command runs).
fn console(env: &mut Environment) -> ExitCode {
    if std::io::stdin().is_terminal() && std::io::stdout().is_terminal() {
        crate::repl::run(env)
    } else {
        command_loop(env)
    }
}

/// Reads commands from standard input until end of input or `(exit)`.
fn command_loop(env: &mut Environment) -> ExitCode {
    let interactive = std::io::stdin().is_terminal();
    if interactive {
        env.write(
            "stdout",
            &format!(
                "         clipsx {} (CLIPS 6.4 compatible)\n",
                env!("CARGO_PKG_VERSION")
            ),
        );
    }
    let stdin = std::io::stdin();
    let mut pending = String::new();
    let mut splitter = CommandSplitter::new();
    env.write("stdout", PROMPT);
    env.flush();
    for line in stdin.lock().lines() {
        let Ok(line) = line else { break };
        pending.push_str(&line);
        pending.push('\n');
        let complete = line
            .chars()
            .chain(['\n'])
            .any(|c| splitter.push(c).is_some());
        if !complete {
            continue;
        }
        let file = SourceFile::new("command", std::mem::take(&mut pending));
        let len = file.text().len();
        env.run_command(&file, 0..len, true);
        if let Some(code) = env.exit_code() {
            env.flush();
            return exit_code(code);
        }
        env.write("stdout", PROMPT);
        env.flush();
    }
    env.flush();
    ExitCode::SUCCESS
}

fn exit_code(code: i32) -> ExitCode {
    ExitCode::from(code.clamp(0, 255) as u8)
}
