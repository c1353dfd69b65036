//! The interactive REPL on a terminal: CLIPS's console (the same commands, output and echo
//! of values, through the runtime's `run_command`) on a line editor with history, completion,
//! multi-line input, Ctrl-C that stops a running command, and `:` inspection commands.
//!
//! Input is cut into commands as CLIPS's console cuts it ([`CommandSplitter`]): a command
//! ends with the line that balances its parentheses; until then the continuation prompt is
//! shown. Unlike CLIPS, which runs only the first form of such a text, every form on it runs,
//! in order.

mod helper;
mod history;
mod inspect;

use clipsx_lang::command::{top_level_forms, CommandSplitter};
use clipsx_lang::lexer::tokenize;
use clipsx_lang::SourceFile;
use clipsx_runtime::load::PROMPT;
use clipsx_runtime::Environment;
use rustyline::error::ReadlineError;
use rustyline::history::FileHistory;
use rustyline::{CompletionType, Config, Editor};
use std::process::ExitCode;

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
    let mut session = Session::default();
    loop {
        if let Some(h) = editor.helper_mut() {
            h.names = helper::Names::of(env);
        }
        env.flush();
        let prompt = if session.pending.is_empty() {
            PROMPT
        } else {
            CONTINUATION
        };
        let line = match editor.readline(prompt) {
            Ok(line) => line,
            // Ctrl-C at the prompt drops what was typed, unfinished lines included.
            Err(ReadlineError::Interrupted) => {
                session = Session::default();
                continue;
            }
            Err(ReadlineError::Eof) => break,
            Err(e) => {
                eprintln!("clipsx: cannot read the terminal: {e}");
                break;
            }
        };
        if session.pending.is_empty() && line.trim_start().starts_with(':') {
            remember(&mut editor, history.as_deref(), line.trim());
            if inspect::run(env, line.trim()) == inspect::Next::Quit {
                break;
            }
            continue;
        }
        let Some(command) = session.push_line(&line) else {
            continue;
        };
        remember(&mut editor, history.as_deref(), command.trim_end());
        env.clear_interrupt();
        run_forms(env, command);
        env.clear_interrupt();
        if let Some(code) = env.exit_code() {
            env.flush();
            return ExitCode::from(code.clamp(0, 255) as u8);
        }
    }
    env.flush();
    ExitCode::SUCCESS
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

/// The text typed so far that does not make a complete command yet.
#[derive(Default)]
struct Session {
    pending: String,
    splitter: CommandSplitter,
}

impl Session {
    /// Adds a line (which may hold several lines, from a paste or the history); returns the
    /// text of the complete commands it finishes, keeping an unfinished rest for later.
    fn push_line(&mut self, line: &str) -> Option<String> {
        let start = self.pending.len();
        self.pending.push_str(line);
        self.pending.push('\n');
        let mut complete_to = None;
        for (i, c) in self.pending[start..].char_indices() {
            if self.splitter.push(c).is_some() {
                complete_to = Some(start + i + c.len_utf8());
            }
        }
        let end = complete_to?;
        let rest = self.pending.split_off(end);
        let command = std::mem::replace(&mut self.pending, rest);
        if self.pending.trim().is_empty() && self.splitter.is_empty() {
            self.pending.clear();
        }
        Some(command)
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
    fn a_command_is_complete_when_its_parentheses_balance() {
        let mut s = Session::default();
        assert_eq!(s.push_line("(deftemplate person"), None);
        assert_eq!(s.pending, "(deftemplate person\n");
        assert_eq!(
            s.push_line("  (slot name))").as_deref(),
            Some("(deftemplate person\n  (slot name))\n")
        );
        assert!(s.pending.is_empty());
        assert_eq!(s.push_line("(a) (b)").as_deref(), Some("(a) (b)\n"));
    }

    #[test]
    fn a_pasted_text_runs_its_complete_commands_and_keeps_the_rest() {
        let mut s = Session::default();
        assert_eq!(s.push_line("(a)\n(b").as_deref(), Some("(a)\n"));
        assert_eq!(s.pending, "(b\n");
        assert_eq!(s.push_line(")").as_deref(), Some("(b\n)\n"));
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
