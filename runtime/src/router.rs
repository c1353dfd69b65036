//! All text output goes through the router, by CLIPS logical name (`t`, `stdout`, `stderr`,
//! `stdwrn`, ...). The host chooses where it ends up: the process's streams, a capture buffer
//! (tests, Python), or anything implementing [`Output`].

use std::io::Write;

/// Where routed text is written.
pub trait Output: Send {
    fn write(&mut self, logical_name: &str, text: &str);
    fn flush(&mut self) {}
}

/// True for the logical names CLIPS sends to the error stream.
pub fn is_error_stream(logical_name: &str) -> bool {
    matches!(logical_name, "stderr" | "werror" | "stdwrn" | "wwarning")
}

/// The logical names the console's router writes to (`t` is `stdout`; `nil` discards).
pub fn is_output_name(logical_name: &str) -> bool {
    is_error_stream(logical_name)
        || matches!(
            logical_name,
            "stdout" | "wdisplay" | "wtrace" | "wdialog" | "wprompt"
        )
}

/// Console text to stdout, errors and warnings to stderr, in order.
#[derive(Default)]
pub struct StdStreams;

impl Output for StdStreams {
    fn write(&mut self, logical_name: &str, text: &str) {
        if is_error_stream(logical_name) {
            let _ = std::io::stdout().flush();
            let _ = std::io::stderr().write_all(text.as_bytes());
        } else {
            let _ = std::io::stdout().write_all(text.as_bytes());
        }
    }

    fn flush(&mut self) {
        let _ = std::io::stdout().flush();
        let _ = std::io::stderr().flush();
    }
}

/// Everything written, in order, in one string.
#[derive(Default, Clone, Debug)]
pub struct Capture {
    pub text: String,
}

impl Output for Capture {
    fn write(&mut self, _logical_name: &str, text: &str) {
        self.text.push_str(text);
    }
}

/// A capture that can be read while the environment owns the writer.
#[derive(Clone, Default)]
pub struct SharedCapture(pub std::sync::Arc<std::sync::Mutex<String>>);

impl SharedCapture {
    pub fn take(&self) -> String {
        std::mem::take(&mut self.0.lock().expect("capture lock"))
    }
}

impl Output for SharedCapture {
    fn write(&mut self, _logical_name: &str, text: &str) {
        self.0.lock().expect("capture lock").push_str(text);
    }
}

/// The router of one environment.
pub struct Router {
    output: Box<dyn Output>,
    /// Files opened by `open` (each a logical name of its own) and the dribble file.
    pub(crate) files: crate::files::Files,
}

impl Router {
    pub fn new(output: Box<dyn Output>) -> Router {
        Router {
            output,
            files: Default::default(),
        }
    }

    /// Writes to the output (and the dribble); a name that is not the console's may be a
    /// file opened by `open` (the console's router comes first, as in CLIPS).
    pub fn write(&mut self, logical_name: &str, text: &str) {
        if text.is_empty() {
            return;
        }
        if !is_output_name(logical_name) && self.files.write(logical_name, text) {
            return;
        }
        self.files.dribble(text);
        self.output.write(logical_name, text);
    }

    pub fn flush(&mut self) {
        self.output.flush();
    }

    pub fn set_output(&mut self, output: Box<dyn Output>) {
        self.output = output;
    }
}
