//! Golden-program tests: every `tests/programs/<suite>/<area>/<case>.clp` runs through the
//! `clipsx` binary as `clipsx -f2 <case>.clp` (in the case's folder, standard output and error
//! merged) and must print exactly `<case>.out`.
//!
//! Two suites:
//! * `clips/`: CLIPS-compatible programs. Their `.out` files are CLIPS 6.4's output, made by
//!   `../shared/tools/clips-ref` and re-checked against CLIPS by `.ci/run`.
//! * `clipsx/`: clipsx-only behaviour (extensions CLIPS does not have).
//!
//! Cases are found by walking the folders; files under a `data/` folder are inputs of other
//! cases, not cases. `CLIPSX_BLESS=1 cargo test --test golden` writes missing or changed
//! `.out` files: from clips-ref for the `clips/` suite (never from clipsx), from clipsx for
//! the `clipsx/` suite.

use libtest_mimic::{Arguments, Failed, Trial};
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    let args = Arguments::from_args();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/programs");
    let expected_failures = expected_failures(&root);
    let mut trials = Vec::new();
    for suite in ["clips", "clipsx"] {
        let mut cases = Vec::new();
        collect_cases(&root.join(suite), &mut cases);
        cases.sort();
        for case in cases {
            let name = case
                .strip_prefix(&root)
                .unwrap()
                .with_extension("")
                .display()
                .to_string();
            let from_clips = suite == "clips";
            let reason = expected_failures
                .iter()
                .find(|(c, _)| *c == name)
                .map(|(_, r)| r.clone());
            trials.push(Trial::test(name, move || match reason {
                None => run_case(&case, from_clips),
                Some(reason) => match run_case(&case, from_clips) {
                    Err(_) => Ok(()),
                    Ok(()) => Err(format!(
                        "listed in expected-failures.txt ({reason}) but passes now: remove it from the list"
                    )
                    .into()),
                },
            }));
        }
    }
    libtest_mimic::run(&args, trials).exit();
}

/// `tests/programs/expected-failures.txt`: cases that must fail, each with its reason.
fn expected_failures(root: &Path) -> Vec<(String, String)> {
    let text = std::fs::read_to_string(root.join("expected-failures.txt")).unwrap_or_default();
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| match l.split_once(char::is_whitespace) {
            Some((case, reason)) => (case.to_string(), reason.trim().to_string()),
            None => (l.to_string(), String::new()),
        })
        .collect()
}

fn collect_cases(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n != "data") {
                collect_cases(&path, out);
            }
        } else if path.extension().is_some_and(|e| e == "clp") {
            out.push(path);
        }
    }
}

/// Output of `command` with standard error merged into standard output, in order.
fn merged_output(mut command: Command) -> Result<String, Failed> {
    let output = command
        .output()
        .map_err(|e| format!("cannot run {command:?}: {e}"))?;
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

fn clipsx_output(case: &Path) -> Result<String, Failed> {
    let dir = case.parent().unwrap();
    let exit = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/exit.clp");
    let mut command = Command::new("sh");
    command
        .current_dir(dir)
        .arg("-c")
        .arg("exec \"$0\" -f2 \"$1\" -f2 \"$2\" 2>&1 </dev/null")
        .arg(env!("CARGO_BIN_EXE_clipsx"))
        .arg(case.file_name().unwrap())
        .arg(exit);
    merged_output(command)
}

/// `$CLIPS_REF`, else `../shared/tools/clips-ref` beside the checkout, else `/work/shared`'s.
fn clips_ref_path() -> std::path::PathBuf {
    if let Some(path) = std::env::var_os("CLIPS_REF") {
        return path.into();
    }
    let beside = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/tools/clips-ref");
    if beside.exists() {
        return beside;
    }
    "/work/shared/tools/clips-ref".into()
}

fn clips_reference(case: &Path) -> Result<String, Failed> {
    let tool = clips_ref_path();
    let mut command = Command::new("sh");
    command
        .current_dir(case.parent().unwrap())
        .arg("-c")
        .arg("exec \"$0\" \"$1\" 2>&1 </dev/null")
        .arg(tool)
        .arg(case.file_name().unwrap());
    let output = command
        .output()
        .map_err(|e| format!("cannot run {command:?}: {e}"))?;
    if !output.status.success() {
        // A failed reference run (clipspy missing, the tool crashed) must never become an
        // expected output.
        return Err(format!(
            "clips-ref failed on {}:\n{}",
            case.display(),
            String::from_utf8_lossy(&output.stdout)
        )
        .into());
    }
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

fn run_case(case: &Path, from_clips: bool) -> Result<(), Failed> {
    let expected_path = case.with_extension("out");
    let actual = clipsx_output(case)?;
    let bless = std::env::var_os("CLIPSX_BLESS").is_some();
    let expected = std::fs::read_to_string(&expected_path).ok();
    if bless {
        let blessed = if from_clips {
            clips_reference(case)?
        } else {
            actual.clone()
        };
        if expected.as_deref() != Some(blessed.as_str()) {
            std::fs::write(&expected_path, &blessed).map_err(|e| e.to_string())?;
        }
        return compare(&blessed, &actual);
    }
    match expected {
        Some(expected) => compare(&expected, &actual),
        None => Err(format!(
            "{} is missing; write it with CLIPSX_BLESS=1 (clips/ cases take CLIPS's output)",
            expected_path.display()
        )
        .into()),
    }
}

fn compare(expected: &str, actual: &str) -> Result<(), Failed> {
    if expected == actual {
        return Ok(());
    }
    let mut report = String::from("output differs (- expected, + clipsx):\n");
    let (e, a): (Vec<_>, Vec<_>) = (
        expected.split_inclusive('\n').collect(),
        actual.split_inclusive('\n').collect(),
    );
    let first = e
        .iter()
        .zip(&a)
        .position(|(x, y)| x != y)
        .unwrap_or(e.len().min(a.len()));
    let from = first.saturating_sub(3);
    for line in &e[from..e.len().min(first + 8)] {
        report.push_str(&format!("- {}", line.escape_debug()));
        report.push('\n');
    }
    for line in &a[from..a.len().min(first + 8)] {
        report.push_str(&format!("+ {}", line.escape_debug()));
        report.push('\n');
    }
    report.push_str(&format!("(first difference at line {})", first + 1));
    Err(report.into())
}
