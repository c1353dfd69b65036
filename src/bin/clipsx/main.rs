//! The `clipsx` command line: `run`, `check`, `repl`, and the CLIPS console's own flags
//! (`-f`, `-f2`, `-l`) so that scripts written for the `clips` binary run unchanged.

mod allocator;
mod check;
mod console;
mod repl;
mod rl;

use clap::{Parser as ClapParser, Subcommand};
use std::process::ExitCode;

const EXAMPLES: &str = "\
Examples:
  clipsx run rules.clp                 load rules.clp, reset and run
  clipsx run domains/blocksworld.clp --selector random --seed 3
  clipsx spaces domains/blocksworld.clp   print the RL observation and action spaces
  clipsx train domains/blocksworld.clp --out policies/blocksworld --steps 200000 --envs 2
  clipsx eval domains/blocksworld.clp --selector random,central,rl --policy policies/blocksworld
  clipsx run domains/blocksworld.clp --selector rl --policy policies/blocksworld --seed 4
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
        /// With --selector rl: the policy to follow (policies/NAME, its .json or .safetensors).
        #[arg(long, value_name = "FILE")]
        policy: Option<String>,
    },
    /// Print a goal-reasoning domain's RL spaces: every feature and action name, sizes and
    /// the schema hash (computed after loading and (reset)).
    Spaces {
        #[arg(required = true)]
        files: Vec<String>,
    },
    /// Train a policy with masked PPO (sb3-contrib MaskablePPO's algorithm and defaults),
    /// one engine per thread, driving the domain's rules as `run --selector rl` does.
    Train {
        #[arg(required = true)]
        files: Vec<String>,
        /// The policy's base path: writes OUT.safetensors, OUT.json and OUT.csv.
        #[arg(long, value_name = "OUT")]
        out: String,
        /// Decisions to train for (rounded up to whole rollouts).
        #[arg(long, value_name = "N", default_value_t = 100_000)]
        steps: u64,
        /// Engines (threads) playing episodes at once.
        #[arg(long, value_name = "N", default_value_t = 1)]
        envs: usize,
        #[arg(long, value_name = "S", default_value_t = 0)]
        seed: u64,
        /// Decisions per engine per rollout (MaskablePPO's n_steps).
        #[arg(long, value_name = "N", default_value_t = 2048)]
        n_steps: usize,
        /// Minibatch size.
        #[arg(long, value_name = "N", default_value_t = 64)]
        batch_size: usize,
        /// Passes over each rollout.
        #[arg(long, value_name = "N", default_value_t = 10)]
        epochs: usize,
        #[arg(long, value_name = "LR", default_value_t = 3e-4)]
        learning_rate: f32,
        /// Entropy coefficient.
        #[arg(long, value_name = "C", default_value_t = 0.0)]
        ent_coef: f32,
        /// Multiply every reward by this in training (scores stay unscaled), e.g. 0.01 for
        /// a domain that awards points in the hundreds.
        #[arg(long, value_name = "F", default_value_t = 1.0)]
        reward_scale: f32,
        /// Write a checkpoint every N updates (0: only at the end).
        #[arg(long, value_name = "N", default_value_t = 10)]
        checkpoint_every: u64,
        /// Start from this policy's weights (it must fit the domain's spaces).
        #[arg(long, value_name = "FILE")]
        init_from: Option<String>,
        /// Warm start: the first N of the --steps decisions play the priority selector's
        /// choice and train the policy to imitate it (behaviour cloning); PPO follows.
        #[arg(long, value_name = "N", default_value_t = 0)]
        imitate: u64,
        /// In the imitation phase, the share (0-1) of decisions that play the policy's own
        /// choice while learning the teacher's (DAgger); 0: pure behaviour cloning.
        #[arg(long, value_name = "F", default_value_t = 0.0)]
        dagger: f64,
    },
    /// Play the same seeded episodes with each selector and print the score statistics.
    Eval {
        #[arg(required = true)]
        files: Vec<String>,
        /// Comma-separated selectors (priority or central, random, rl, or a domain's NAME).
        #[arg(long, value_name = "LIST", default_value = "random,central,rl")]
        selector: String,
        /// The policy the rl selector follows.
        #[arg(long, value_name = "FILE")]
        policy: Option<String>,
        /// Games per selector [default: 100, or the domain's benchmark set].
        #[arg(long, value_name = "N")]
        games: Option<usize>,
        /// The first game's seed (game i plays seed S + i) [default: the domain's benchmark
        /// set, ?*BENCHMARK-SEEDS*, if it has one; else 1].
        #[arg(long, value_name = "S")]
        seed: Option<u32>,
        /// Print a JSON object keyed by selector instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Draw the learning curve of a training run (the CSV `train` writes) as a PNG.
    Plot {
        /// The run's CSV (policies/NAME.csv).
        csv: String,
        /// Where to write the PNG [default: the CSV's path with .png].
        #[arg(long, value_name = "FILE")]
        out: Option<String>,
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
    allocator::configure_late();
    allocator::register_probe();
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
            policy,
        }) => console::run_files(
            &files,
            &console::RunOptions {
                selector: selector.as_deref(),
                seed,
                policy: policy.as_deref(),
            },
        ),
        Some(Command::Spaces { files }) => rl::spaces(&files),
        Some(Command::Plot { csv, out }) => rl::plot(&csv, out.as_deref()),
        Some(Command::Train {
            files,
            out,
            steps,
            envs,
            seed,
            n_steps,
            batch_size,
            epochs,
            learning_rate,
            ent_coef,
            reward_scale,
            checkpoint_every,
            init_from,
            imitate,
            dagger,
        }) => {
            let init = match init_from.map(|p| clipsx_rl::Policy::load(std::path::Path::new(&p))) {
                None => None,
                Some(Ok(p)) => Some(p),
                Some(Err(e)) => {
                    eprintln!("clipsx: --init-from: {e}");
                    return ExitCode::FAILURE;
                }
            };
            let mut config = clipsx_rl::train::TrainConfig {
                out: out.into(),
                total_steps: steps,
                envs,
                seed,
                checkpoint_every,
                domain: files.join(" "),
                init,
                imitate,
                dagger,
                ..Default::default()
            };
            config.hyper.n_steps = n_steps;
            config.hyper.batch_size = batch_size;
            config.hyper.n_epochs = epochs;
            config.hyper.learning_rate = learning_rate;
            config.hyper.ent_coef = ent_coef;
            config.hyper.reward_scale = reward_scale;
            rl::train(&files, config)
        }
        Some(Command::Eval {
            files,
            selector,
            policy,
            games,
            seed,
            json,
        }) => rl::eval(&files, &selector, policy.as_deref(), games, seed, json),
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
