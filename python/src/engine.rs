//! `clipsx._native.Environment`: one engine with the whole function library, its output
//! routed to Python and its diagnostics recorded, so that a failed call raises
//! `clipsx.CLIPSError` with the CLIPS id, file, line and column. The engine runs with the
//! GIL released (it is `Send`); the Python-facing class in `clipsx/engine.py` wraps this.

use crate::errors::clips_error;
use crate::output::{PyOutput, Sink};
use crate::values::{fact, from_python, to_python};
use clipsx_lang::diagnostic::ErrorId;
use clipsx_lang::Arity;
use clipsx_runtime::reported::Reported;
use clipsx_runtime::{ArgTypes, Environment as Engine, Value};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, MutexGuard};

/// The first exception a Python function called from a rule raised during a call.
type PendingError = Arc<Mutex<Option<PyErr>>>;

#[pyclass(module = "clipsx._native")]
pub struct Environment {
    engine: Mutex<Engine>,
    output: PyOutput,
    pending: PendingError,
    /// Names of Python functions, leaked once each (the registry keeps `&'static str`).
    names: Mutex<HashMap<String, &'static str>>,
}

/// What a call left behind: its diagnostics and error-stream text.
struct After {
    diagnostics: Vec<Reported>,
    errors: String,
}

impl After {
    fn failed(&self) -> bool {
        self.diagnostics.iter().any(|d| d.error)
    }
}

impl Environment {
    fn lock(&self) -> PyResult<MutexGuard<'_, Engine>> {
        match self.engine.try_lock() {
            Ok(g) => Ok(g),
            Err(std::sync::TryLockError::Poisoned(p)) => Ok(p.into_inner()),
            Err(std::sync::TryLockError::WouldBlock) => Err(PyRuntimeError::new_err(
                "the environment is busy (a Python function called from its rules cannot use it while it runs)",
            )),
        }
    }

    /// Runs `f` on the engine (with the GIL released when `detach`), then collects what it
    /// reported; a Python function's exception is raised as it is.
    fn call<R: Send>(
        &self,
        py: Python<'_>,
        detach: bool,
        f: impl FnOnce(&mut Engine) -> R + Send,
    ) -> PyResult<(R, After)> {
        let mut engine = self.lock()?;
        engine.take_diagnostics();
        self.output.take_errors();
        let e: &mut Engine = &mut engine;
        let r = if detach { py.detach(|| f(e)) } else { f(e) };
        let after = After {
            diagnostics: engine.take_diagnostics(),
            errors: self.output.take_errors(),
        };
        drop(engine);
        if let Some(err) = self
            .pending
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
        {
            return Err(err);
        }
        Ok((r, after))
    }

    fn fail(after: &After, text: Option<&str>, fallback: &str) -> PyErr {
        clips_error(&after.diagnostics, &after.errors, text, fallback)
    }

    /// Evaluates `text` (a command or a construct) and returns its value.
    fn eval_value(&self, py: Python<'_>, text: &str) -> PyResult<Option<Value>> {
        let owned = text.to_string();
        let (value, after) = self.call(py, true, move |e| e.eval_str(&owned))?;
        match value {
            Some(v) if !after.failed() => Ok(Some(v)),
            Some(_) => Err(Self::fail(&after, Some(text), "the command failed")),
            None if after.diagnostics.is_empty() && after.errors.is_empty() => {
                if text.trim().is_empty() {
                    Ok(None)
                } else {
                    Err(Self::fail(&after, Some(text), "the command failed"))
                }
            }
            None => Err(Self::fail(&after, Some(text), "the command failed")),
        }
    }
}

#[pymethods]
impl Environment {
    #[new]
    fn new() -> Environment {
        let mut engine = clipsx_stdlib::environment();
        let output = PyOutput::new();
        engine.set_output(Box::new(output.clone()));
        engine.record_diagnostics(true);
        Environment {
            engine: Mutex::new(engine),
            output,
            pending: Default::default(),
            names: Default::default(),
        }
    }

    /// Loads the constructs of a file (CLIPS `load*`).
    fn load(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let p = path.to_string_lossy().into_owned();
        let shown = p.clone();
        let (r, after) = self.call(py, true, move |e| e.load_file(&p, false))?;
        match r {
            Err(e) => Err(PyOSError::new_err(format!("cannot read {shown}: {e}"))),
            Ok(true) if !after.failed() => Ok(()),
            Ok(_) => Err(Self::fail(&after, None, &format!("{shown} did not load"))),
        }
    }

    /// Loads constructs from a string (as `load` does a file, the file named `name`).
    #[pyo3(signature = (text, name = "string"))]
    fn load_string(&self, py: Python<'_>, text: &str, name: &str) -> PyResult<()> {
        let file = Arc::new(clipsx_lang::SourceFile::new(name, text));
        let (ok, after) = self.call(py, true, move |e| e.load_source(file, false))?;
        if ok && !after.failed() {
            Ok(())
        } else {
            Err(Self::fail(&after, None, "the constructs did not load"))
        }
    }

    /// Defines one construct (CLIPS `build`).
    fn build(&self, py: Python<'_>, construct: &str) -> PyResult<()> {
        if !construct.trim_start().starts_with("(def") {
            return Err(PyValueError::new_err(
                "build takes one construct, (deftemplate ...), (defrule ...), ...: use eval for expressions",
            ));
        }
        self.eval_value(py, construct).map(|_| ())
    }

    /// Evaluates a command or expression and returns its value.
    fn eval<'py>(&self, py: Python<'py>, expression: &str) -> PyResult<Bound<'py, PyAny>> {
        match self.eval_value(py, expression)? {
            Some(v) => to_python(py, &*self.lock()?, &v),
            None => Ok(py.None().into_bound(py)),
        }
    }

    /// Asserts a fact written as CLIPS text, `(point (x 1))`; returns the fact, or None if
    /// it already existed and duplication is off.
    fn assert_string<'py>(&self, py: Python<'py>, fact_text: &str) -> PyResult<Bound<'py, PyAny>> {
        let v = self.eval_value(py, &format!("(assert {fact_text})"))?;
        match v {
            Some(Value::Fact(id)) => fact(py, &*self.lock()?, id),
            _ => Ok(py.None().into_bound(py)),
        }
    }

    fn reset(&self, py: Python<'_>) -> PyResult<()> {
        let (_, after) = self.call(py, true, |e| e.reset())?;
        if after.failed() {
            return Err(Self::fail(&after, None, "reset failed"));
        }
        Ok(())
    }

    fn clear(&self, py: Python<'_>) -> PyResult<()> {
        self.eval_value(py, "(clear)").map(|_| ())
    }

    /// Fires rules until the agenda is empty (or `limit` rules); returns how many fired.
    /// An error in a rule's actions raises after the run stopped.
    #[pyo3(signature = (limit = None))]
    fn run(&self, py: Python<'_>, limit: Option<i64>) -> PyResult<i64> {
        if limit.is_some_and(|l| l < 0) {
            return Err(PyValueError::new_err(
                "the limit must be at least 0 (None: no limit)",
            ));
        }
        let (n, after) = self.call(py, true, move |e| e.run(limit))?;
        if after.failed() {
            return Err(Self::fail(&after, None, "an error stopped the run"));
        }
        Ok(n)
    }

    /// Every fact, in fact-index order, as `clipsx.Fact`.
    fn facts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let engine = self.lock()?;
        let mut ids: Vec<_> = engine.facts().iter().map(|f| f.id).collect();
        ids.sort_by_key(|id| id.0);
        let items: PyResult<Vec<_>> = ids.into_iter().map(|id| fact(py, &engine, id)).collect();
        PyList::new(py, items?)
    }

    /// `(name, slot names, pretty form)` of each deftemplate of the current module.
    fn templates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let names = match self.eval_value(py, "(get-deftemplate-list)")? {
            Some(Value::Multifield(m)) => m
                .as_slice()
                .iter()
                .filter_map(|v| v.lexeme().map(String::from))
                .collect::<Vec<_>>(),
            _ => Vec::new(),
        };
        let engine = self.lock()?;
        let mut out = Vec::new();
        for name in names {
            let Some(id) = engine.find_template(&name) else {
                continue;
            };
            let t = engine.templates().get(id);
            let slots: Vec<String> = t.slots.iter().map(|s| s.name.clone()).collect();
            out.push((name, slots, t.pretty.clone()));
        }
        PyList::new(py, out)
    }

    /// `(name, pretty form)` of each defrule, in definition order.
    fn rules<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let engine = self.lock()?;
        let out: Vec<(String, String)> = engine
            .rules()
            .iter()
            .map(|r| (r.name.clone(), r.pretty.clone()))
            .collect();
        PyList::new(py, out)
    }

    fn get_global<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        let engine = self.lock()?;
        match engine.global(name) {
            Some(v) => to_python(py, &engine, v),
            None => Err(PyValueError::new_err(format!(
                "there is no defglobal ?*{name}*"
            ))),
        }
    }

    fn set_global(&self, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = from_python(value)?;
        if self.lock()?.set_global(name, v) {
            Ok(())
        } else {
            Err(PyValueError::new_err(format!(
                "there is no defglobal ?*{name}*"
            )))
        }
    }

    /// Makes `function` callable from rules as `(name arg...)`: its arguments arrive as
    /// Python values, its result goes back as a CLIPS value, an exception it raises stops
    /// the evaluation (`[CLIPSX40]`) and is raised again from the call that ran it.
    fn define_function(&self, name: &str, function: Py<PyAny>) -> PyResult<()> {
        if name.is_empty() || name.contains(|c: char| c.is_whitespace() || "()&|~;\"<".contains(c))
        {
            return Err(PyValueError::new_err(format!(
                "{name:?} is not a CLIPS function name"
            )));
        }
        let key: &'static str = {
            let mut names = self.names.lock().unwrap_or_else(|e| e.into_inner());
            names
                .entry(name.to_string())
                .or_insert_with(|| Box::leak(name.to_string().into_boxed_str()))
        };
        let pending = self.pending.clone();
        self.lock()?
            .add_function(key, Arity::ANY, ArgTypes::ANY, move |env, args| {
                let result = Python::attach(|py| -> PyResult<Value> {
                    let values: PyResult<Vec<_>> =
                        args.values.iter().map(|v| to_python(py, env, v)).collect();
                    let out = function.call1(py, PyTuple::new(py, values?)?)?;
                    from_python(out.bind(py))
                });
                result.map_err(|err| {
                    let text = err.to_string();
                    let mut slot = pending.lock().unwrap_or_else(|e| e.into_inner());
                    if slot.is_none() {
                        *slot = Some(err);
                    }
                    drop(slot);
                    env.error(
                        ErrorId::CLIPSX_HOST_FUNCTION,
                        format!("Function '{key}' raised {text}"),
                    )
                })
            });
        Ok(())
    }

    /// Sends the output to `callback(logical_name, text)`; None: to `sys.stdout`/`stderr`.
    fn set_output(&self, callback: Option<Py<PyAny>>) {
        self.output.set_sink(match callback {
            Some(f) => Sink::Callback(f),
            None => Sink::Std,
        });
    }

    /// Keeps the output in a buffer, read (and emptied) by `take_output`.
    fn capture_output(&self) {
        self.output.set_sink(Sink::Capture(String::new()));
    }

    fn take_output(&self) -> String {
        self.output.take_captured()
    }
}
