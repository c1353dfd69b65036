//! `load` and `batch*` of arbitrary text into an environment with the function library:
//! reading, defining and evaluating must never panic. Output is captured and dropped.
#![no_main]

use clipsx_lang::SourceFile;
use clipsx_runtime::router::Capture;
use clipsx_runtime::BatchMode;
use libfuzzer_sys::fuzz_target;
use std::sync::Arc;

fuzz_target!(|data: &[u8]| {
    let file = Arc::new(SourceFile::from_bytes("fuzz.clp", data));
    // Commands that touch the file system or the process are not fuzzed.
    if ["load", "batch", "exit"].iter().any(|w| file.text().contains(w)) {
        return;
    }
    let mut env = clipsx_stdlib::environment();
    env.set_output(Box::new(Capture::default()));
    // Fuzzed programs may loop forever; the step limit bounds them.
    env.set_step_limit(Some(200_000));
    env.load_source(Arc::clone(&file), true);
    env.batch_source(file, BatchMode::Silent);
});
