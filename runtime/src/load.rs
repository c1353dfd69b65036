//! Reading code into an environment: `load` (constructs only), `batch` (commands, as if typed
//! at the console) and single commands. Every message is printed as CLIPS prints it.

use crate::env::{Environment, Loading};
use crate::eval::{Frame, Unwind};
use crate::value::Value;
use clipsx_lang::ast::{Construct, ConstructKind, Item};
use clipsx_lang::command::batch_commands;
use clipsx_lang::{Parser, SourceFile};
use std::sync::Arc;

/// How a batch file is run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BatchMode {
    /// `batch*` / `-f2`: commands run silently.
    Silent,
    /// `batch` / `-f`: each command is echoed after a `CLIPS> ` prompt, with its result.
    Echo,
}

/// The prompt CLIPS's console prints.
pub const PROMPT: &str = "CLIPS> ";

impl Environment {
    /// `(load FILE)` (`progress` true: a mark per construct) or `(load* FILE)`. Returns
    /// `Ok(true)` when every construct loaded, `Err` when the file cannot be read.
    pub fn load_file(&mut self, path: &str, progress: bool) -> std::io::Result<bool> {
        let bytes = std::fs::read(path)?;
        Ok(self.load_source(Arc::new(SourceFile::from_bytes(path, &bytes)), progress))
    }

    /// Loads constructs from text (`load-from-string`, tests, embedding).
    pub fn load_source(&mut self, file: Arc<SourceFile>, progress: bool) -> bool {
        let mut ok = true;
        let mut parser = Parser::new(&file);
        if self.loading.is_empty() {
            self.loaded_sources.push(Arc::clone(&file));
        }
        self.loading.push(Loading {
            file: Arc::clone(&file),
            at: Default::default(),
            progress,
        });
        loop {
            let result = {
                let mut view = self.parse_env();
                parser.next_construct(&mut view)
            };
            let Some(result) = result else { break };
            if let Some(l) = self.loading.last_mut() {
                l.at = clipsx_lang::Span::point(parser.last_end().saturating_sub(1));
            }
            if progress && self.watch.compilations {
                if let Some(named) = parser.last_named().cloned() {
                    self.announce_compilation(&named);
                }
            } else if progress {
                if let Some(keyword) = parser.last_construct_named() {
                    self.write("stdout", progress_mark(keyword));
                }
            }
            for warning in parser.take_warnings() {
                self.report(&warning);
            }
            match result {
                Ok(construct) => {
                    if self.define(construct).is_err() {
                        parser.abandon_construct();
                        ok = false;
                    }
                }
                Err(diag) => {
                    self.report(&diag);
                    ok = false;
                }
            }
            if self.exit_code.is_some() {
                break;
            }
        }
        self.loading.pop();
        // The progress marks end with a line break; what compilations print ends its lines.
        if progress && !self.watch.compilations {
            self.write("stdout", "\n");
        }
        ok
    }

    /// `(batch FILE)` / `(batch* FILE)`: runs the file's commands. `Err` when it cannot be
    /// read. A `batch` asked for while a batch file is being read becomes CLIPS's next input:
    /// the command that asked finishes (and prints its TRUE) first.
    pub fn batch_file(&mut self, path: &str, mode: BatchMode) -> std::io::Result<()> {
        let bytes = std::fs::read(path)?;
        let file = Arc::new(SourceFile::from_bytes(path, &bytes));
        if mode == BatchMode::Echo && self.batch_depth > 0 {
            self.pending_batches.push(file);
        } else {
            self.batch_source(file, mode);
        }
        Ok(())
    }

    /// Runs every command of `file` as CLIPS's batch reader cuts them: a command ends with
    /// the line that balances it, and only its first form runs.
    pub fn batch_source(&mut self, file: Arc<SourceFile>, mode: BatchMode) {
        let outermost = self.batch_depth == 0;
        self.batch_depth += 1;
        self.batch_commands_of(&file, mode);
        self.batch_depth -= 1;
        if outermost {
            self.pending_batches.clear();
        }
        if mode == BatchMode::Echo
            && outermost
            && self.exit_code.is_none()
            && !self.interrupt.is_interrupted()
        {
            self.write("stdout", PROMPT);
        }
    }

    fn batch_commands_of(&mut self, file: &Arc<SourceFile>, mode: BatchMode) {
        if mode == BatchMode::Echo {
            self.batch_input.push(crate::files::BatchInput {
                file: Arc::clone(file),
                pos: 0,
                echo: Vec::new(),
                pushed: Vec::new(),
            });
            self.batch_echo_commands(file);
            self.flush_batch_echo();
            self.batch_input.pop();
            return;
        }
        for range in batch_commands(file.text()) {
            self.run_command(file, range, false);
            if self.run_pending_batches() {
                return;
            }
        }
    }

    /// `batch`'s loop: each command is echoed and run; what it reads from standard input
    /// comes from the file after it (see [`crate::files::BatchInput`]).
    fn batch_echo_commands(&mut self, file: &Arc<SourceFile>) {
        loop {
            let pos = self.batch_input.last().map_or(0, |b| b.pos);
            let Some(range) = clipsx_lang::command::next_batch_command(file.text(), pos) else {
                return;
            };
            if let Some(b) = self.batch_input.last_mut() {
                b.pos = range.end;
            }
            self.write("stdout", PROMPT);
            self.write("stdout", &file.text()[range.clone()]);
            self.run_command(file, range, true);
            self.flush_batch_echo();
            if self.run_pending_batches() {
                return;
            }
        }
    }

    /// Runs the batch files the last command asked for (`(batch F)` inside a batch), until
    /// one exits or is interrupted; true when the caller's batch is to stop too.
    fn run_pending_batches(&mut self) -> bool {
        let stop = |env: &Self| env.exit_code.is_some() || env.interrupt.is_interrupted();
        while let Some(next) = self.pending_batches.pop() {
            if stop(self) {
                break;
            }
            self.batch_commands_of(&next, BatchMode::Echo);
        }
        stop(self)
    }

    /// Runs the first form of `file[range]` as a console command; `print_result` prints
    /// its value as the interactive console does, and keeps the variables it binds for the
    /// next such command (CLIPS's prompt and `-f` do; `batch*` and `-f2` do not).
    pub fn run_command(
        &mut self,
        file: &SourceFile,
        range: std::ops::Range<usize>,
        print_result: bool,
    ) {
        let mut parser = Parser::with_range(file, range);
        parser.set_completion_errors(false);
        let item = {
            let mut view = self.parse_env();
            parser.next_command(&mut view)
        };
        for warning in parser.take_warnings() {
            self.report(&warning);
        }
        match item {
            None => {}
            Some(Err(diag)) => self.report(&diag),
            Some(Ok(Item::Construct(construct))) => self.define_command(construct, &mut parser),
            Some(Ok(Item::Expr(expr))) => {
                // The console's commands share their variables; batch* commands do not.
                let mut frame = if print_result {
                    std::mem::take(&mut self.console_frame)
                } else {
                    Frame::new()
                };
                self.error_value = None;
                self.halt_warning = None;
                let result = self.eval_command(&expr, &mut frame);
                if print_result {
                    self.console_frame = frame;
                }
                if !print_result {
                    return;
                }
                match result {
                    Ok(value) if value != Value::Void => {
                        // Strings in quotes but not escaped: CLIPS's PrintAtom at the console.
                        let text = format!("{}\n", value.listing_form());
                        self.write("stdout", &text);
                    }
                    // A deffunction or generic function that fails still answers FALSE,
                    // and the console prints it.
                    Err(crate::eval::Unwind::Error) if self.is_procedure_call(&expr) => {
                        self.write("stdout", "FALSE\n");
                    }
                    // A failing builtin's value is printed too: its usual error value (FALSE,
                    // 0, "", () ... after its type) or the one it chose for its failure.
                    Err(crate::eval::Unwind::Error) => {
                        if let Some(value) = self.failed_command_value(&expr) {
                            if value != Value::Void {
                                let text = format!("{}\n", value.listing_form());
                                self.write("stdout", &text);
                            }
                        }
                    }
                    _ => {}
                }
            }
        }
    }

    /// The value a failing command still has, which the console prints after the error: a
    /// builtin's error value, the value `bind` was given, FALSE for a control form.
    fn failed_command_value(&mut self, expr: &clipsx_lang::ast::Expr) -> Option<Value> {
        use clipsx_lang::ast::{ExprKind, QueryKind};
        match &expr.kind {
            ExprKind::Call(_) | ExprKind::Bind(_) => self.error_value.take(),
            ExprKind::If(_)
            | ExprKind::While(_)
            | ExprKind::LoopForCount(_)
            | ExprKind::Switch(_)
            | ExprKind::Foreach(_) => Some(Value::boolean(false)),
            // A failing fact-set query: FALSE, or () for the find functions.
            ExprKind::Query(q) => Some(match q.kind {
                QueryKind::FindFact
                | QueryKind::FindAllFacts
                | QueryKind::FindInstance
                | QueryKind::FindAllInstances => Value::Multifield(Default::default()),
                _ => Value::boolean(false),
            }),
            _ => None,
        }
    }

    /// Whether `expr`, failing, still has FALSE for its value at the console: a call of a
    /// deffunction, a generic function or a method, or a variable.
    fn is_procedure_call(&self, expr: &clipsx_lang::ast::Expr) -> bool {
        use clipsx_lang::ast::ExprKind;
        let call = match &expr.kind {
            // An unbound variable typed at the prompt answers FALSE too. (A failing control
            // form answers FALSE only when its condition fails, which is not known here.)
            ExprKind::Variable(_) | ExprKind::MultiVariable(_) => return true,
            // So does a call whose spliced arguments fail its arity check.
            ExprKind::Call(call) if call.expands() => return true,
            ExprKind::Call(call) => call,
            _ => return false,
        };
        let name = call.name.text.as_str();
        let dispatches = [
            "call-next-method",
            "override-next-method",
            "call-specific-method",
        ];
        dispatches.contains(&name)
            || (!call.builtin
                && (self.deffunction_key(name).is_some() || self.generic_to_call(name).is_some()))
    }

    /// Defines a construct given as a command, with the rest of a multi-part construct.
    fn define_command(&mut self, construct: Construct, parser: &mut Parser<'_>) {
        let multi_part = matches!(construct.kind, ConstructKind::Defglobal(_));
        if self.define(construct).is_err() {
            return;
        }
        if multi_part {
            loop {
                let next = {
                    let mut view = self.parse_env();
                    parser.continue_construct(&mut view)
                };
                match next {
                    None => break,
                    Some(Err(diag)) => {
                        self.report(&diag);
                        break;
                    }
                    Some(Ok(part)) => {
                        if self.define(part).is_err() {
                            break;
                        }
                    }
                }
            }
        }
    }

    /// Evaluates one command given as text (the first form of it), printing nothing but
    /// what the command prints. Returns its value, or `None` after an error.
    pub fn eval_str(&mut self, text: &str) -> Option<Value> {
        let file = SourceFile::new("command", text);
        let mut parser = Parser::new(&file);
        let item = {
            let mut view = self.parse_env();
            parser.next_command(&mut view)
        };
        match item? {
            Err(diag) => {
                self.report(&diag);
                None
            }
            Ok(Item::Construct(c)) => self.define(c).ok().map(|_| Value::Void),
            Ok(Item::Expr(expr)) => match self.eval_command(&expr, &mut Frame::new()) {
                Ok(v) | Err(Unwind::Return(v)) => Some(v),
                Err(_) => None,
            },
        }
    }
}

/// The character CLIPS's `load` prints for each construct.
fn progress_mark(keyword: &str) -> &'static str {
    match keyword {
        "deftemplate" => "%",
        "defrule" => "*",
        "deffacts" => "$",
        "defglobal" => ":",
        "deffunction" => "!",
        "defmodule" => "+",
        "defgeneric" => "^",
        "defmethod" => "&",
        "defclass" => "#",
        "definstances" => "@",
        "defmessage-handler" => "~",
        _ => "",
    }
}
