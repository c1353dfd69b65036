//! Files as routers: `(open "data.txt" data "r")` makes the logical name `data` read from
//! (or write to) the file, as CLIPS's file router does; `dribble-on` copies console output
//! to a file. Reading from `stdin` (or `t`) reads the process's standard input.

use crate::env::Environment;
use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};

/// The access modes `open` accepts, as C's `fopen` names them.
pub const MODES: [&str; 12] = [
    "r", "w", "a", "rb", "wb", "ab", "r+", "w+", "a+", "r+b", "w+b", "a+b",
];

/// True when `mode` is a mode `open` accepts (`"rb+"` spellings included).
pub fn valid_mode(mode: &str) -> bool {
    MODES.contains(&mode) || matches!(mode, "rb+" | "wb+" | "ab+")
}

/// A byte source read one character at a time, with pushed-back characters.
struct Input {
    reader: Box<dyn BufRead + Send>,
    pushed: Vec<u8>,
}

impl Input {
    fn getc(&mut self) -> Option<u8> {
        if let Some(c) = self.pushed.pop() {
            return Some(c);
        }
        let buf = self.reader.fill_buf().ok()?;
        let c = *buf.first()?;
        self.reader.consume(1);
        Some(c)
    }
}

struct OpenFile {
    input: Option<Input>,
    output: Option<File>,
}

/// The files `open` has opened, by logical name, and the dribble file.
#[derive(Default)]
pub struct Files {
    open: HashMap<String, OpenFile>,
    /// Logical names in the order they were opened (so `(close)` is deterministic).
    order: Vec<String>,
    stdin: Option<Input>,
    dribble: Option<File>,
}

impl Files {
    pub fn is_open(&self, name: &str) -> bool {
        self.open.contains_key(name)
    }

    /// Opens `path` in a C `fopen` mode under `name`; false when the file cannot be opened.
    pub fn open(&mut self, name: &str, path: &str, mode: &str) -> bool {
        let base = mode.replace('b', "");
        let mut options = OpenOptions::new();
        match base.as_str() {
            "r" => options.read(true),
            "w" => options.write(true).create(true).truncate(true),
            "a" => options.append(true).create(true),
            "r+" => options.read(true).write(true),
            "w+" => options.read(true).write(true).create(true).truncate(true),
            "a+" => options.read(true).append(true).create(true),
            _ => return false,
        };
        let Ok(file) = options.open(path) else {
            return false;
        };
        let reads = base.starts_with('r') || base.ends_with('+');
        let writes = base != "r";
        let output = if writes { file.try_clone().ok() } else { None };
        if writes && output.is_none() {
            return false;
        }
        let input = reads.then(|| Input {
            reader: Box::new(BufReader::new(file)),
            pushed: Vec::new(),
        });
        self.open
            .insert(name.to_string(), OpenFile { input, output });
        self.order.push(name.to_string());
        true
    }

    /// Closes the file opened as `name`; false if none is.
    pub fn close(&mut self, name: &str) -> bool {
        let Some(mut file) = self.open.remove(name) else {
            return false;
        };
        self.order.retain(|n| n != name);
        if let Some(out) = &mut file.output {
            let _ = out.flush();
        }
        true
    }

    /// Closes every file; false if none was open.
    pub fn close_all(&mut self) -> bool {
        let names = std::mem::take(&mut self.order);
        let any = !names.is_empty();
        for name in names {
            self.close(&name);
        }
        any
    }

    /// Writes to the file opened as `name`; false if `name` is not an open file. (Writing
    /// to a file opened only for reading does nothing, as in C.)
    pub fn write(&mut self, name: &str, text: &str) -> bool {
        match self.open.get_mut(name) {
            Some(file) => {
                if let Some(out) = &mut file.output {
                    let _ = out.write_all(text.as_bytes());
                }
                true
            }
            None => false,
        }
    }

    /// The next byte read from `name` (`stdin` reads the process's standard input):
    /// `Some(None)` at end of file, `None` when `name` is not a readable router.
    pub fn getc(&mut self, name: &str) -> Option<Option<u8>> {
        if is_stdin(name) {
            let input = self.stdin.get_or_insert_with(|| Input {
                reader: Box::new(BufReader::new(std::io::stdin())),
                pushed: Vec::new(),
            });
            return Some(input.getc());
        }
        let file = self.open.get_mut(name)?;
        Some(file.input.as_mut().and_then(Input::getc))
    }

    /// Pushes a byte back, to be read again first.
    pub fn ungetc(&mut self, name: &str, c: u8) {
        let input = if is_stdin(name) {
            self.stdin.as_mut()
        } else {
            self.open.get_mut(name).and_then(|f| f.input.as_mut())
        };
        if let Some(input) = input {
            input.pushed.push(c);
        }
    }

    /// Starts copying console output to `path` (replacing a dribble already on); false when
    /// the file cannot be created.
    pub fn dribble_on(&mut self, path: &str) -> bool {
        self.dribble_off();
        match File::create(path) {
            Ok(f) => {
                self.dribble = Some(f);
                true
            }
            Err(_) => false,
        }
    }

    /// Stops the dribble; false if none was on.
    pub fn dribble_off(&mut self) -> bool {
        match self.dribble.take() {
            Some(mut f) => {
                let _ = f.flush();
                true
            }
            None => false,
        }
    }

    pub fn dribble_active(&self) -> bool {
        self.dribble.is_some()
    }

    /// Console output, copied to the dribble file when one is on; a console that reads its
    /// input itself (the REPL's line editor) also records the prompt and the typed line here,
    /// as CLIPS's dribble records what its console reads.
    pub fn dribble(&mut self, text: &str) {
        if let Some(f) = &mut self.dribble {
            let _ = f.write_all(text.as_bytes());
        }
    }
}

/// The logical names that read the process's standard input.
pub fn is_stdin(name: &str) -> bool {
    matches!(name, "stdin" | "t")
}

/// A batch file being run by `batch`: CLIPS reads standard input from it, so `read` and
/// friends take the lines after the command running (and they are echoed, as the console
/// echoes its input).
pub(crate) struct BatchInput {
    pub file: std::sync::Arc<clipsx_lang::SourceFile>,
    pub pos: usize,
    pub echo: Vec<u8>,
}

impl Environment {
    /// The next byte read from `name`: for standard input while `batch` runs a file, the
    /// file's next byte (echoed a line at a time); `None` when `name` is no input.
    pub fn getc(&mut self, name: &str) -> Option<Option<u8>> {
        if is_stdin(name) {
            if let Some(b) = self.batch_input.last_mut() {
                if let Some(&c) = b.file.text().as_bytes().get(b.pos) {
                    b.pos += 1;
                    b.echo.push(c);
                    if c == b'\n' {
                        self.flush_batch_echo();
                    }
                    return Some(Some(c));
                }
            }
        }
        self.router.files.getc(name)
    }

    /// Pushes a byte read from `name` back.
    pub fn ungetc(&mut self, name: &str, c: u8) {
        if is_stdin(name) {
            if let Some(b) = self.batch_input.last_mut() {
                if b.pos > 0 && b.file.text().as_bytes().get(b.pos - 1) == Some(&c) {
                    b.pos -= 1;
                    if b.echo.last() == Some(&c) {
                        b.echo.pop();
                    }
                    return;
                }
            }
        }
        self.router.files.ungetc(name, c);
    }

    /// Writes what was read from the running batch file and not echoed yet.
    pub(crate) fn flush_batch_echo(&mut self) {
        let Some(b) = self.batch_input.last_mut() else {
            return;
        };
        let bytes = std::mem::take(&mut b.echo);
        if !bytes.is_empty() {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            self.write("stdout", &text);
        }
    }

    /// The files opened with `open`, and the dribble.
    pub fn files(&mut self) -> &mut Files {
        &mut self.router.files
    }

    /// True when `name` is a logical name output can be written to: a console name or an
    /// open file.
    pub fn is_output_router(&self, name: &str) -> bool {
        crate::router::is_output_name(name) || self.router.files.is_open(name)
    }

    /// True when `name` can be read from: standard input or an open file.
    pub fn is_input_router(&self, name: &str) -> bool {
        is_stdin(name) || self.router.files.is_open(name)
    }
}
