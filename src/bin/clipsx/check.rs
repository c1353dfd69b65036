//! `clipsx check`: syntax diagnostics with file, line, column and the code underlined.

use clipsx_lang::diagnostic::Report;
use clipsx_lang::SourceFile;
use std::io::IsTerminal;
use std::process::ExitCode;

/// Reads each file on its own and prints every syntax diagnostic.
pub fn check_syntax(files: &[String]) -> ExitCode {
    let handler = report_handler();
    let mut errors = 0usize;
    let mut warnings = 0usize;
    for path in files {
        let bytes = match std::fs::read(path) {
            Ok(b) => b,
            Err(e) => {
                eprintln!("error: cannot read {path}: {e}");
                errors += 1;
                continue;
            }
        };
        let file = SourceFile::from_bytes(path, &bytes);
        for diag in clipsx_lang::check_file(&file) {
            if diag.is_error() {
                errors += 1;
            } else {
                warnings += 1;
            }
            let report = Report::new(diag, &file);
            let mut out = String::new();
            let _ = handler.render_report(&mut out, &report);
            eprint!("{out}");
        }
    }
    eprintln!(
        "checked {} file{}: {errors} error{}, {warnings} warning{}",
        files.len(),
        plural(files.len()),
        plural(errors),
        plural(warnings)
    );
    if errors > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

/// Loads the files in order into one environment, printing what `load` prints.
pub fn check_loaded(files: &[String]) -> ExitCode {
    let mut env = clipsx_stdlib::environment();
    let mut ok = true;
    for path in files {
        match env.load_file(path, false) {
            Ok(loaded) => ok &= loaded,
            Err(e) => {
                eprintln!("error: cannot read {path}: {e}");
                ok = false;
            }
        }
    }
    env.flush();
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn report_handler() -> miette::GraphicalReportHandler {
    let theme = if std::io::stderr().is_terminal() {
        miette::GraphicalTheme::unicode()
    } else {
        miette::GraphicalTheme::unicode_nocolor()
    };
    miette::GraphicalReportHandler::new_themed(theme)
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}
