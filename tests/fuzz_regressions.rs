//! Replays `fuzz/regressions/*`: the inputs the fuzz targets once had trouble with must read,
//! load and run (under a step limit) without panicking; `fuzz/regressions/ops/*` go through
//! the `ops` target's interpreter, as does a seeded sweep of generated operation sequences.

#[path = "../fuzz/ops/program.rs"]
mod ops_program;

use clipsx::lang::SourceFile;
use clipsx::runtime::router::Capture;
use clipsx::runtime::BatchMode;
use std::sync::Arc;

#[test]
fn every_regression_input_reads_and_runs_without_panicking() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fuzz/regressions");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).expect("the regression folder exists") {
        let path = entry.unwrap().path();
        if path.is_dir() || path.extension().is_some_and(|e| e == "md") {
            continue;
        }
        let bytes = std::fs::read(&path).unwrap();
        let file = Arc::new(SourceFile::from_bytes(path.display().to_string(), &bytes));
        let _ = clipsx::lang::check_file(&file);
        let _ = clipsx::lang::parse_file(&file);
        let mut env = clipsx::Environment::new();
        env.set_output(Box::new(Capture::default()));
        env.set_step_limit(Some(200_000));
        env.load_source(Arc::clone(&file), true);
        env.batch_source(file, BatchMode::Silent);
        count += 1;
    }
    assert!(count >= 1, "no regression inputs found");
}

fn quiet_environment() -> clipsx::RawEnvironment {
    let mut env = clipsx::Environment::new();
    env.set_output(Box::new(Capture::default()));
    env
}

#[test]
fn every_ops_regression_keeps_the_invariants() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fuzz/regressions/ops");
    for entry in std::fs::read_dir(dir).expect("the ops regression folder exists") {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            continue;
        }
        let bytes = std::fs::read(&path).unwrap();
        if let Err(broken) = ops_program::run_ops(quiet_environment(), &bytes) {
            panic!("{}: {broken}", path.display());
        }
    }
}

/// A deterministic sweep (xorshift) of operation sequences, so that the invariants are
/// exercised on every `cargo test`, not only under libFuzzer.
#[test]
fn generated_operation_sequences_keep_the_invariants() {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for case in 0..1000 {
        let len = 2 * (next() % 60) as usize;
        let bytes: Vec<u8> = (0..len).map(|_| next() as u8).collect();
        if let Err(broken) = ops_program::run_ops(quiet_environment(), &bytes) {
            panic!("case {case} {bytes:?}: {broken}");
        }
    }
}
