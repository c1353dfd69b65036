//! Where an environment's printing goes in Python: a callable `(logical_name, text)`, a
//! buffer read with `take_output()`, or (the default) Python's `sys.stdout` and
//! `sys.stderr`. The error-stream text of each call is also kept, for its exception.

use clipsx_runtime::router::{is_error_stream, Output};
use pyo3::prelude::*;
use std::sync::{Arc, Mutex};

pub enum Sink {
    /// `sys.stdout` / `sys.stderr`, looked up at each write (so redirections apply).
    Std,
    Callback(Py<PyAny>),
    Capture(String),
}

struct Shared {
    sink: Sink,
    /// Error-stream text since the last `take_errors`.
    errors: String,
}

#[derive(Clone)]
pub struct PyOutput(Arc<Mutex<Shared>>);

impl PyOutput {
    pub fn new() -> PyOutput {
        PyOutput(Arc::new(Mutex::new(Shared {
            sink: Sink::Std,
            errors: String::new(),
        })))
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Shared> {
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }

    pub fn set_sink(&self, sink: Sink) {
        self.lock().sink = sink;
    }

    /// The captured text (empty unless capturing).
    pub fn take_captured(&self) -> String {
        match &mut self.lock().sink {
            Sink::Capture(s) => std::mem::take(s),
            _ => String::new(),
        }
    }

    pub fn take_errors(&self) -> String {
        std::mem::take(&mut self.lock().errors)
    }
}

impl Output for PyOutput {
    fn write(&mut self, logical_name: &str, text: &str) {
        // The engine may run with the GIL released: take it for the Python side.
        Python::attach(|py| {
            let target = {
                let mut s = self.lock();
                if is_error_stream(logical_name) {
                    s.errors.push_str(text);
                }
                match &mut s.sink {
                    Sink::Capture(buf) => {
                        buf.push_str(text);
                        return;
                    }
                    Sink::Callback(f) => Ok(f.clone_ref(py)),
                    Sink::Std => Err(()),
                }
            };
            // The lock is released before calling Python, which may print again.
            let result = match target {
                Ok(f) => f.call1(py, (logical_name, text)).map(|_| ()),
                Err(()) => {
                    let name = if is_error_stream(logical_name) {
                        "stderr"
                    } else {
                        "stdout"
                    };
                    py.import("sys")
                        .and_then(|sys| sys.getattr(name))
                        .and_then(|stream| stream.call_method1("write", (text,)))
                        .map(|_| ())
                }
            };
            if let Err(e) = result {
                // A failing router must not stop the engine; Python reports it as unraisable.
                e.write_unraisable(py, None);
            }
        });
    }
}
