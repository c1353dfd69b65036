//! Replays `fuzz/regressions/*`: the inputs the fuzz targets once had trouble with must read,
//! load and run (under a step limit) without panicking.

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
        if path.extension().is_some_and(|e| e == "md") {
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
