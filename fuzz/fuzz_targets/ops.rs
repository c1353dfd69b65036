//! Random sequences of assert / retract / modify / duplicate / run / reset / set-strategy on a
//! fixed rule set (`fuzz/ops/program.rs`): no panic, and the matcher's and truth
//! maintenance's invariants hold after every run to completion.
#![no_main]

#[path = "../ops/program.rs"]
mod program;

use clipsx_runtime::router::Capture;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut env = clipsx_stdlib::environment();
    env.set_output(Box::new(Capture::default()));
    if let Err(broken) = program::run_ops(env, data) {
        panic!("invariant broken: {broken}");
    }
});
