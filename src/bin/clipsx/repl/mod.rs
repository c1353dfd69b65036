//! The interactive REPL on a terminal: CLIPS's console (the same commands, output and echo
//! of values, through the runtime's `run_command`) on a line editor with history, completion,
//! multi-line input, Ctrl-C that stops a running command, and `:` inspection commands.
//!
//! A command is complete at the end of a line that closes every parenthesis it opened
//! ([`input`]); until then the continuation prompt is shown. Unlike CLIPS, which runs only
//! the first form of such a text, every form of it runs, in order.

mod helper;
mod history;
mod input;
mod inspect;

use clipsx_lang::command::top_level_forms;
use clipsx_lang::lexer::tokenize;
use clipsx_lang::SourceFile;
use clipsx_runtime::load::PROMPT;
use clipsx_runtime::router::{Output, StdStreams};
use clipsx_runtime::Environment;
use rustyline::error::ReadlineError;
use rustyline::history::FileHistory;
use rustyline::{CompletionType, Config, Editor};
use std::process::ExitCode;
use std::sync::{Arc, Mutex};

/// The prompt while a command's parentheses are still open.
pub const CONTINUATION: &str = "  ...> ";

/// Runs the REPL until `:quit`, `(exit)`, Ctrl-D or end of input.
pub fn run(env: &mut Environment) -> ExitCode {
    let config = Config::builder()
        .auto_add_history(false)
        .history_ignore_dups(true)
        .map(|b| b.completion_type(CompletionType::List).build())
        .unwrap_or_default();
    let mut editor: Editor<helper::ReplHelper, FileHistory> = match Editor::with_config(config) {
        Ok(editor) => editor,
        Err(e) => {
            eprintln!("clipsx: cannot start the line editor: {e}");
            return ExitCode::FAILURE;
        }
    };
    editor.set_helper(Some(helper::ReplHelper::default()));
    let history = history::path();
    if let Some(path) = &history {
        // A missing file is a first session, not an error.
        let _ = editor.load_history(path);
    }
    // Ctrl-C while a command runs arrives as SIGINT (the editor reads keys itself, so at
    // the prompt it is a key): it stops the engine, not the process.
    let interrupt = env.interrupt_handle();
    if let Err(e) = ctrlc::set_handler(move || interrupt.interrupt()) {
        eprintln!("clipsx: Ctrl-C will not stop a running command: {e}");
    }
    env.write(
        "stdout",
        &format!(
            "         clipsx {} (CLIPS 6.4 compatible; :help for the REPL's commands)\n",
            env!("CARGO_PKG_VERSION")
        ),
    );
    let terminal = Terminal::default();
    env.set_output(Box::new(terminal.clone()));
    std::panic::set_hook(Box::new(|info| {
        eprintln!("clipsx: internal error ({info}); the command was abandoned. Please report it.");
    }));
    let mut session = input::Session::default();
    loop {
        if let Some(h) = editor.helper_mut() {
            h.names = helper::Names::of(env);
            h.pending = session.pending().to_string();
        }
        env.flush();
        let prompt = if session.is_empty() {
            PROMPT
        } else {
            CONTINUATION
        };
        let (before, prompt) = prompt_after(&terminal.take_tail(), prompt);
        if !before.is_empty() {
            print!("{before}");
        }
        let read = editor.readline(&prompt);
        terminal.take_tail();
        let line = match read {
            Ok(line) => {
                // The dribble gets what CLIPS's console would have echoed: its prompt (not the
                // REPL's continuation prompt) and the line.
                let shown = if session.is_empty() { PROMPT } else { "" };
                env.files().dribble(&format!("{shown}{line}\n"));
                line
            }
            // Ctrl-C at the prompt drops what was typed, unfinished lines included.
            Err(ReadlineError::Interrupted) => {
                session = input::Session::default();
                continue;
            }
            // Ctrl-D: the shell's prompt comes on a line of its own.
            Err(ReadlineError::Eof) => {
                println!();
                break;
            }
            Err(e) => {
                eprintln!("clipsx: cannot read the terminal: {e}");
                break;
            }
        };
        if session.is_empty() && line.trim_start().starts_with(':') {
            remember(&mut editor, history.as_deref(), line.trim());
            let next = guarded(|| inspect::run(env, line.trim()));
            if next == Some(inspect::Next::Quit) {
                break;
            }
            continue;
        }
        let Some(command) = session.push_line(&line) else {
            continue;
        };
        remember(&mut editor, history.as_deref(), command.trim_end());
        env.clear_interrupt();
        guarded(|| run_forms(env, command));
        env.clear_interrupt();
        if let Some(code) = env.exit_code() {
            env.flush();
            return ExitCode::from(code.clamp(0, 255) as u8);
        }
    }
    env.flush();
    ExitCode::SUCCESS
}

/// Runs one command so that a bug in clipsx abandons that command, not the session: the
/// panic hook has already printed what went wrong. `None` when it panicked.
fn guarded<T>(f: impl FnOnce() -> T) -> Option<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).ok()
}

/// The console's output on the terminal (CLIPS's streams, as `StdStreams` writes them), and
/// what was written since the last newline: the next prompt is drawn after it, as CLIPS's
/// console does after `(printout t "x")`.
#[derive(Clone, Default)]
struct Terminal {
    tail: Arc<Mutex<String>>,
}

impl Terminal {
    fn take_tail(&self) -> String {
        std::mem::take(&mut *self.tail.lock().unwrap_or_else(|e| e.into_inner()))
    }
}

impl Output for Terminal {
    fn write(&mut self, logical_name: &str, text: &str) {
        StdStreams.write(logical_name, text);
        let mut tail = self.tail.lock().unwrap_or_else(|e| e.into_inner());
        match text.rfind('\n') {
            Some(i) => *tail = text[i + 1..].to_string(),
            None => tail.push_str(text),
        }
    }

    fn flush(&mut self) {
        StdStreams.flush();
    }
}

/// The longest unfinished output line the prompt is drawn after; past it (or when it holds
/// control characters, whose width the editor cannot know) the prompt starts a new line.
const MAX_TAIL: usize = 40;

/// What to print before reading, and the prompt to read with, after output that left the
/// unfinished line `tail`: the editor redraws its prompt from the line's start, so a short
/// tail becomes part of the prompt (the screen then shows what CLIPS's console shows).
fn prompt_after(tail: &str, prompt: &str) -> (&'static str, String) {
    if tail.is_empty() {
        ("", prompt.to_string())
    } else if tail.chars().count() <= MAX_TAIL && !tail.chars().any(char::is_control) {
        ("", format!("{tail}{prompt}"))
    } else {
        ("\n", prompt.to_string())
    }
}

/// Adds a command to the history and saves the file, so that no session's history is lost.
fn remember(
    editor: &mut Editor<helper::ReplHelper, FileHistory>,
    path: Option<&std::path::Path>,
    entry: &str,
) {
    if entry.is_empty() {
        return;
    }
    let _ = editor.add_history_entry(entry);
    if let Some(path) = path {
        history::prepare(path);
        let _ = editor.save_history(path);
    }
}

/// Runs every top-level form of `text` as a console command, printing values as CLIPS's
/// console does. Each form's text runs up to the next form, so the last keeps the line's end.
fn run_forms(env: &mut Environment, text: String) {
    let tokens = tokenize(&text);
    let mut starts: Vec<usize> = top_level_forms(&tokens)
        .iter()
        .map(|f| tokens[f.first].span.start as usize)
        .collect();
    if starts.is_empty() {
        return;
    }
    // The first form keeps what comes before it (comments), as the console's text does.
    starts[0] = 0;
    let file = SourceFile::new("command", text);
    let len = file.text().len();
    for (i, &start) in starts.iter().enumerate() {
        let end = starts.get(i + 1).copied().unwrap_or(len);
        env.run_command(&file, start..end, true);
        if env.exit_code().is_some() || env.interrupt_handle().is_interrupted() {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clipsx_runtime::router::SharedCapture;

    #[test]
    fn the_prompt_follows_an_unfinished_output_line() {
        assert_eq!(prompt_after("", PROMPT), ("", "CLIPS> ".to_string()));
        assert_eq!(prompt_after("x", PROMPT), ("", "xCLIPS> ".to_string()));
        assert_eq!(
            prompt_after("abc", CONTINUATION),
            ("", "abc  ...> ".to_string())
        );
        let long = "y".repeat(MAX_TAIL + 1);
        assert_eq!(prompt_after(&long, PROMPT), ("\n", "CLIPS> ".to_string()));
        assert_eq!(
            prompt_after("\x1b[1mbold", PROMPT),
            ("\n", "CLIPS> ".to_string())
        );
    }

    #[test]
    fn the_terminal_remembers_the_text_after_the_last_newline() {
        let mut t = Terminal::default();
        t.write("stdout", "");
        assert_eq!(t.take_tail(), "");
        t.write("stdout", "done\nab");
        t.write("stderr", "c");
        assert_eq!(t.take_tail(), "abc");
        assert_eq!(t.take_tail(), "");
        t.write("stdout", "line\n");
        assert_eq!(t.take_tail(), "");
    }

    #[test]
    fn a_panicking_command_is_abandoned_not_the_session() {
        assert_eq!(guarded(|| 1), Some(1));
        assert_eq!(
            guarded(|| -> i32 { panic!("a bug (expected by this test)") }),
            None
        );
    }

    /// Lines a person might type by mistake, half-finished constructs, odd characters.
    const ODD_LINES: &[&str] = &[
        ")",
        "(",
        "\"",
        "\\",
        "?",
        "?*",
        "$?",
        "&|~",
        "(defrule",
        "(deftemplate a (slot",
        "(assert (a (b",
        "(a))((",
        "(bind ?*x* 1)",
        "(defglobal ?*x* = )",
        "(deffunction f (?x $?y ?z) ?x)",
        "(printout t \"é ü \u{1F600}\" crlf) ; ü",
        "(assert (é))",
        "(facts é)",
        ":",
        ": facts",
        ":facts",
        ":facts é a=",
        ":goals",
        ":goals extra words",
        ":help é",
        "(defrule r (a ?x&:(> ?x) =>",
        "(run -1)",
        "(str-cat \"\\\" x)",
        "\t\u{0}\u{7f}",
    ];

    #[test]
    fn no_typed_line_panics() {
        let mut env = clipsx_stdlib::environment();
        let out = SharedCapture::default();
        env.set_output(Box::new(out.clone()));
        env.load_str("(deftemplate a (slot b))");
        for line in ODD_LINES {
            // Completion and hints at every place of the line, alone and after an open fact.
            for pending in ["", "(assert (a\n"] {
                let helper = helper::ReplHelper {
                    names: helper::Names::of(&env),
                    pending: pending.to_string(),
                };
                for (pos, _) in line.char_indices().chain([(line.len(), ' ')]) {
                    let (start, _) = helper.candidates(line, pos);
                    assert!(start <= pos);
                    let _ = helper.hint_at(&line[..pos], pos);
                }
            }
            let mut session = input::Session::default();
            if line.starts_with(':') {
                inspect::run(&mut env, line.trim());
            } else if let Some(command) = session.push_line(line) {
                run_forms(&mut env, command);
            } else {
                // Never run unfinished by the REPL, but the reader copes with it too.
                run_forms(&mut env, format!("{line}\n"));
            }
        }
        assert!(!out.take().is_empty());
        // The environment still works.
        run_forms(&mut env, "(+ 1 2)\n".into());
        assert_eq!(out.take(), "3\n");
    }

    #[test]
    fn every_form_of_a_line_runs_with_its_value_echoed() {
        let mut env = clipsx_stdlib::environment();
        let out = SharedCapture::default();
        env.set_output(Box::new(out.clone()));
        run_forms(&mut env, "(+ 1 2) (+ 3 4) abc\n".into());
        assert_eq!(out.take(), "3\n7\nabc\n");
        run_forms(&mut env, "; nothing\n".into());
        assert_eq!(out.take(), "");
    }
}
