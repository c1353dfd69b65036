//! Files as routers: `(open "data.txt" data "r")` makes the logical name `data` read from
//! (or write to) the file, as CLIPS's file router does; `dribble-on` copies console output
//! to a file. Reading from `stdin` (or `t`) reads the process's standard input.

use crate::env::Environment;
use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom, Write};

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

/// How many bytes a file reads ahead at a time.
const READ_AHEAD: usize = 8192;

/// A file `open` opened, used the way C's stdio uses a `FILE`: one position for reading and
/// writing, a read-ahead buffer, and characters pushed back by `unget-char` (or a reader)
/// that come before it. Writes go straight to the file, at the position reading reached.
struct OpenFile {
    file: File,
    reads: bool,
    writes: bool,
    /// Read ahead of the position the program sees: `buffer[at..]` is still to be read.
    buffer: Vec<u8>,
    at: usize,
    pushed: Vec<u8>,
}

impl OpenFile {
    fn getc(&mut self) -> Option<u8> {
        if let Some(c) = self.pushed.pop() {
            return Some(c);
        }
        if !self.reads {
            return None;
        }
        if self.at == self.buffer.len() {
            self.buffer.resize(READ_AHEAD, 0);
            let n = self.file.read(&mut self.buffer).unwrap_or(0);
            self.buffer.truncate(n);
            self.at = 0;
        }
        let c = *self.buffer.get(self.at)?;
        self.at += 1;
        Some(c)
    }

    /// Forgets what was read ahead, moving the file back to the position the program saw.
    fn drop_read_ahead(&mut self) -> bool {
        let unread = (self.buffer.len() - self.at) as i64;
        self.buffer.clear();
        self.at = 0;
        unread == 0 || self.file.seek(SeekFrom::Current(-unread)).is_ok()
    }

    fn write(&mut self, text: &[u8]) {
        if !self.writes {
            return;
        }
        self.pushed.clear();
        if self.drop_read_ahead() {
            let _ = self.file.write_all(text);
        }
    }

    /// The position the program sees (pushed-back characters count back from it, as in
    /// C's `ftell`); `None` when that is before the start or the file cannot tell.
    fn tell(&mut self) -> Option<i64> {
        let os = self.file.stream_position().ok()? as i64;
        let position = os - (self.buffer.len() - self.at) as i64 - self.pushed.len() as i64;
        (position >= 0).then_some(position)
    }

    /// C's `fseek`: pushed-back characters are dropped whether or not it succeeds; false
    /// when the position would be before the start of the file.
    fn seek(&mut self, offset: i64, whence: Whence) -> bool {
        let current = self.tell();
        self.pushed.clear();
        let target = match whence {
            Whence::Start => SeekFrom::Start(offset.max(0) as u64),
            Whence::Current => match current.and_then(|c| c.checked_add(offset)) {
                Some(t) if t >= 0 => SeekFrom::Start(t as u64),
                _ => return false,
            },
            Whence::End => SeekFrom::End(offset),
        };
        if whence == Whence::Start && offset < 0 {
            return false;
        }
        self.buffer.clear();
        self.at = 0;
        self.file.seek(target).is_ok()
    }
}

/// Where `seek` counts its offset from (C's `SEEK_SET`, `SEEK_CUR`, `SEEK_END`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Whence {
    Start,
    Current,
    End,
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
        let Ok(mut file) = options.open(path) else {
            return false;
        };
        // glibc starts a file opened with "a" at its end (and one opened with "a+" at 0).
        if base == "a" && file.seek(SeekFrom::End(0)).is_err() {
            return false;
        }
        let file = OpenFile {
            file,
            reads: base.starts_with('r') || base.ends_with('+'),
            writes: base != "r",
            buffer: Vec::new(),
            at: 0,
            pushed: Vec::new(),
        };
        self.open.insert(name.to_string(), file);
        self.order.push(name.to_string());
        true
    }

    /// Closes the file opened as `name`; false if none is.
    pub fn close(&mut self, name: &str) -> bool {
        let Some(mut file) = self.open.remove(name) else {
            return false;
        };
        self.order.retain(|n| n != name);
        let _ = file.file.flush();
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
                file.write(text.as_bytes());
                true
            }
            None => false,
        }
    }

    /// Flushes the file opened as `name`; false if none is.
    pub fn flush(&mut self, name: &str) -> bool {
        match self.open.get_mut(name) {
            Some(file) => {
                let _ = file.file.flush();
                true
            }
            None => false,
        }
    }

    /// Flushes every open file; false if none is open.
    pub fn flush_all(&mut self) -> bool {
        for file in self.open.values_mut() {
            let _ = file.file.flush();
        }
        !self.open.is_empty()
    }

    /// The position in the file opened as `name`: `None` if no file is open under that name,
    /// `Some(None)` when the position cannot be told (before the start).
    pub fn tell(&mut self, name: &str) -> Option<Option<i64>> {
        self.open.get_mut(name).map(OpenFile::tell)
    }

    /// Moves the position in the file opened as `name`; false if none is, or the position
    /// is not possible.
    pub fn seek(&mut self, name: &str, offset: i64, whence: Whence) -> bool {
        self.open
            .get_mut(name)
            .is_some_and(|f| f.seek(offset, whence))
    }

    /// Back to the start of the file opened as `name`; false if none is.
    pub fn rewind(&mut self, name: &str) -> bool {
        self.open.get_mut(name).is_some_and(|f| {
            f.seek(0, Whence::Start);
            true
        })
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
        Some(file.getc())
    }

    /// Pushes a byte back, to be read again first.
    pub fn ungetc(&mut self, name: &str, c: u8) {
        if is_stdin(name) {
            let input = self.stdin.get_or_insert_with(|| Input {
                reader: Box::new(BufReader::new(std::io::stdin())),
                pushed: Vec::new(),
            });
            input.pushed.push(c);
        } else if let Some(file) = self.open.get_mut(name) {
            file.pushed.push(c);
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
    /// Characters `unget-char` pushed back that are not the file's own (read first).
    pub pushed: Vec<u8>,
}

impl Environment {
    /// The next byte read from `name`: for standard input while `batch` runs a file, the
    /// file's next byte (echoed a line at a time); `None` when `name` is no input.
    pub fn getc(&mut self, name: &str) -> Option<Option<u8>> {
        if is_stdin(name) {
            if let Some(b) = self.batch_input.last_mut() {
                if let Some(c) = b.pushed.pop() {
                    return Some(Some(c));
                }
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
                b.pushed.push(c);
                return;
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
