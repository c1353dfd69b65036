//! The `clipsx` command line: `run`, `check`, `repl`, and the CLIPS console's own flags
//! (`-f`, `-f2`, `-l`) so that scripts written for the `clips` binary run unchanged.

mod check;
mod console;

use clap::{Parser as ClapParser, Subcommand};
use std::process::ExitCode;

const EXAMPLES: &str = "\
Examples:
  clipsx run rules.clp                 load rules.clp, reset and run
  clipsx run domains/blocksworld.clp --selector random --seed 3
  clipsx check src/*.clp               report every syntax error, exit 1 if any
  clipsx check --load a.clp b.clp      load the files in order, report what load reports
  clipsx -f2 script.clp                run a batch file silently, as `clips -f2` does
  clipsx -l rules.clp -f script.bat    load, then run a batch file with echo
  clipsx                               the interactive console";

#[derive(ClapParser)]
#[command(
    name = "clipsx",
    version,
    about = "A CLIPS 6.4-compatible rules engine with reinforcement-learning goal selection",
    after_help = EXAMPLES
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Load the files (as `load*` does), then reset and run.
    Run {
        #[arg(required = true)]
        files: Vec<String>,
        /// The goal selector of a goal-reasoning domain: priority (the default), random,
        /// or any NAME the domain defines as the deffunction goal-select-NAME.
        #[arg(long, value_name = "NAME")]
        selector: Option<String>,
        /// Seed the random number generator after the reset, as `(seed N)` does.
        #[arg(long, value_name = "N")]
        seed: Option<i64>,
    },
    /// Read the files and report every syntax error with its location.
    Check {
        /// Load the files in order into one environment and report what `load` reports
        /// (names are resolved, so calls to undefined functions are errors).
        #[arg(long)]
        load: bool,
        #[arg(required = true)]
        files: Vec<String>,
    },
    /// The interactive console; the files are loaded first.
    Repl { files: Vec<String> },
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    if let Some(actions) = console::compat_flags(&args[1..]) {
        return console::run_compat(actions);
    }
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Run {
            files,
            selector,
            seed,
        }) => console::run_files(
            &files,
            &console::RunOptions {
                selector: selector.as_deref(),
                seed,
            },
        ),
        Some(Command::Check { load, files }) => {
            if load {
                check::check_loaded(&files)
            } else {
                check::check_syntax(&files)
            }
        }
        Some(Command::Repl { files }) => console::repl(&files),
        None => console::repl(&[]),
    }
}
