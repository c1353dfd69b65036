//! `clipsx.CLIPSError`: what a failed call raises, with the CLIPS error id (`PRNTUTIL2`), the
//! file, line and column of the first error reported (None where there is none), every
//! diagnostic, and the text the engine printed to its error stream as the message.

use clipsx_lang::SourceFile;
use clipsx_runtime::reported::Reported;
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    clipsx,
    CLIPSError,
    PyException,
    "An error the CLIPS engine reported: `id` (e.g. 'PRNTUTIL2'), `file`, `line`, `column`, `diagnostics`."
);

/// The exception for a failed call. `text` is the command text for diagnostics that give an
/// offset into it (their line and column are computed from it).
pub fn clips_error(
    diagnostics: &[Reported],
    printed: &str,
    text: Option<&str>,
    fallback: &str,
) -> PyErr {
    let first = diagnostics.iter().find(|d| d.error).or(diagnostics.first());
    let printed = printed.trim();
    let message = if !printed.is_empty() {
        printed.to_string()
    } else if let Some(d) = first {
        match &d.id {
            Some(id) => format!("[{id}] {}", d.message),
            None => d.message.clone(),
        }
    } else {
        fallback.to_string()
    };
    let place = |d: &Reported| -> (Option<String>, Option<u32>, Option<u32>) {
        match (d.offset, text) {
            (Some(offset), Some(t)) if d.file.is_none() => {
                let lc = SourceFile::new("", t).line_col(offset);
                (None, Some(lc.line), Some(lc.column))
            }
            _ => (d.file.clone(), d.line, d.column),
        }
    };
    Python::attach(|py| {
        let err = CLIPSError::new_err(message);
        let value = err.value(py);
        let (id, (file, line, column)) = match first {
            Some(d) => (d.id.clone(), place(d)),
            None => (None, (None, None, None)),
        };
        let all: Vec<_> = diagnostics
            .iter()
            .map(|d| {
                let (f, l, c) = place(d);
                (d.id.clone(), d.message.clone(), f, l, c, d.error)
            })
            .collect();
        let set = || -> PyResult<()> {
            value.setattr("id", id)?;
            value.setattr("file", file)?;
            value.setattr("line", line)?;
            value.setattr("column", column)?;
            value.setattr("diagnostics", all)?;
            Ok(())
        };
        match set() {
            Ok(()) => err,
            Err(e) => e,
        }
    })
}
