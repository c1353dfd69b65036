//! The REPL driven through a pseudo-terminal, as a person at a terminal would use it: the
//! screen it leaves is rendered by a terminal emulator (vt100) and compared whole.
//!
//! The CLIPS-compatible parts of the expected screen (every command's output, the echo of
//! values, the error reports) are what CLIPS 6.4's own console printed for the same input
//! (its `CommandLoop` run on a terminal; `/work/shared/tools/clips-ref` gives the same text
//! for the same commands as a batch file). The REPL's additions are the continuation prompt,
//! every form of a command running, Tab completion, `:facts`, the interrupt's report, and the
//! history a second session recalls. (An interrupt that lands between short firings is
//! checked in `stdlib/tests/interrupt.rs`: the count of firings it allows varies.)
//!
//! The pseudo-terminal has echo off (rexpect sets it so), so a Ctrl-C leaves no `^C` on the
//! screen; the editor draws what is typed itself.

#![cfg(unix)]

use rexpect::session::PtySession;
use std::process::Command;
use std::time::{Duration, Instant};

/// Only so that a broken REPL fails the test instead of hanging it.
const GIVE_UP: Duration = Duration::from_secs(120);

struct Repl {
    session: PtySession,
    screen: vt100::Parser,
}

impl Repl {
    fn start(history: &std::path::Path) -> Repl {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_clipsx"));
        cmd.arg("repl")
            .env("CLIPSX_HISTORY", history)
            .env("TERM", "xterm");
        let session = rexpect::session::spawn_command(cmd, Some(GIVE_UP.as_millis() as u64))
            .expect("clipsx starts on a pseudo-terminal");
        // The editor takes an unsized pseudo-terminal to be 80 columns wide.
        let mut repl = Repl {
            session,
            screen: vt100::Parser::new(500.try_into().unwrap(), 80.try_into().unwrap(), 0),
        };
        repl.wait_for("the first prompt", |s| s.ends_with("\nCLIPS>"));
        repl
    }

    /// Reads output until the screen satisfies `done`.
    fn wait_for(&mut self, what: &str, done: impl Fn(&str) -> bool) {
        let start = Instant::now();
        loop {
            let mut got = false;
            while let Some(c) = self.session.try_read() {
                // rexpect hands over each byte as a char.
                self.screen.process(&[c as u32 as u8]);
                got = true;
            }
            if done(&self.text()) {
                return;
            }
            if !got {
                assert!(
                    start.elapsed() < GIVE_UP,
                    "waited for {what}; the screen is:\n{}",
                    self.text()
                );
                std::thread::sleep(Duration::from_millis(5));
            }
        }
    }

    /// The screen's text, without trailing spaces or blank lines.
    fn text(&self) -> String {
        let contents = self.screen.screen().contents();
        let lines: Vec<&str> = contents.lines().map(str::trim_end).collect();
        lines.join("\n").trim_end().to_string()
    }

    fn prompts(&self) -> usize {
        self.text()
            .lines()
            .filter(|l| l.starts_with("CLIPS>"))
            .count()
    }

    /// Types a line and waits for the next `CLIPS> ` prompt.
    fn line(&mut self, text: &str) {
        let before = self.prompts();
        self.type_line(text);
        self.wait_for(&format!("the prompt after {text}"), |s| {
            s.lines().filter(|l| l.starts_with("CLIPS>")).count() == before + 1
                && s.ends_with("\nCLIPS>")
        });
    }

    /// Types a line that leaves parentheses open, and waits for the continuation prompt.
    fn open_line(&mut self, text: &str) {
        let before = self.text().matches("...>").count();
        self.type_line(text);
        self.wait_for(&format!("the continuation after {text}"), |s| {
            s.matches("...>").count() == before + 1 && s.ends_with("...>")
        });
    }

    fn type_line(&mut self, text: &str) {
        self.session.send(text).unwrap();
        self.session.send("\r").unwrap();
        self.session.flush().unwrap();
    }

    /// Types `text`, presses Tab and waits until the line reads `completed`.
    fn complete(&mut self, text: &str, completed: &str) {
        self.session.send(text).unwrap();
        self.session.send("\t").unwrap();
        self.session.flush().unwrap();
        self.wait_for(&format!("{text} completed"), |s| s.ends_with(completed));
    }

    fn control(&mut self, c: char) {
        self.session.send_control(c).unwrap();
    }
}

/// The session's screen. Lines marked `REPL` are the REPL's own; all others are CLIPS 6.4's.
const EXPECTED: &str = concat!(
    "         clipsx ",
    env!("CARGO_PKG_VERSION"),
    " (CLIPS 6.4 compatible; :help for the REPL's commands)\n",
    "\
CLIPS> (deftemplate person
  ...>   (slot name)
  ...>   (slot age (type INTEGER)))
CLIPS> (assert (person (name ann) (age 41)))
<Fact-1>
CLIPS> (assert (person (name bob) (age 7)) (go))
<Fact-3>
CLIPS> (defrule greet (person (name ?n)) => (printout t \"hello \" ?n crlf))
CLIPS> (ppdefrule greet)
(defrule MAIN::greet
   (person (name ?n))
   =>
   (printout t \"hello \" ?n crlf))
CLIPS> (printout t \"no newline\")
no newlineCLIPS> (agenda)
0      greet: f-2
0      greet: f-1
For a total of 2 activations.
CLIPS> (run 1)
hello bob
CLIPS> (facts)
f-1     (person (name ann) (age 41))
f-2     (person (name bob) (age 7))
f-3     (go)
For a total of 3 facts.
CLIPS> (assert (person (age old)))

[CSTRNCHK1] A literal slot value found in the 'assert' command does not match the allowed types for slot 'age'.
CLIPS> (foo 1)

[EXPRNPSR3] Missing function declaration for 'foo'.
CLIPS> (+ 1 2) (* 3
  ...> 4)
3
12
CLIPS> :facts person age>10
fact  name  age
----  ----  ---
f-1   ann   41
1 fact of person.
CLIPS> (defrule spin (go) => (while (> 1 0)))
CLIPS> (agenda)
0      spin: f-3
0      greet: f-1
For a total of 2 activations.
CLIPS> (watch rules)
CLIPS> (run)
FIRE    1 spin: f-3
[CLIPSX10] Execution interrupted.
[PRCCODE4] Execution halted during the actions of defrule 'spin'.
CLIPS> (facts)
f-1     (person (name ann) (age 41))
f-2     (person (name bob) (age 7))
f-3     (go)
For a total of 3 facts.
CLIPS> (agenda)
0      greet: f-1
For a total of 1 activation.
CLIPS> (run)
FIRE    1 greet: f-1
hello ann
CLIPS> (asse
CLIPS>"
);

#[test]
fn a_session_at_the_terminal() {
    let history = std::env::temp_dir().join(format!("clipsx-repl-{}.history", std::process::id()));
    let _ = std::fs::remove_file(&history);
    let mut repl = Repl::start(&history);

    // A construct over several lines runs when its parentheses balance.
    repl.open_line("(deftemplate person");
    repl.open_line("  (slot name)");
    repl.line("  (slot age (type INTEGER)))");
    repl.line("(assert (person (name ann) (age 41)))");
    // Tab completes a slot of the fact's template, and a rule's name.
    repl.complete(
        "(assert (person (name bob) (a",
        "(assert (person (name bob) (age",
    );
    repl.line(" 7)) (go))");
    repl.line("(defrule greet (person (name ?n)) => (printout t \"hello \" ?n crlf))");
    repl.complete("(ppdefrule gr", "(ppdefrule greet");
    repl.line(")");
    // Output that does not end its line leaves the prompt after it, as in CLIPS.
    repl.type_line("(printout t \"no newline\")");
    repl.wait_for("the prompt after the output", |s| {
        s.ends_with("\nno newlineCLIPS>")
    });
    repl.line("(agenda)");
    repl.line("(run 1)");
    repl.line("(facts)");
    // Errors are reported and the session goes on.
    repl.line("(assert (person (age old)))");
    repl.line("(foo 1)");
    // Every form of a line runs (CLIPS would run only the first).
    repl.open_line("(+ 1 2) (* 3");
    repl.line("4)");
    repl.line(":facts person age>10");

    // Ctrl-C stops a rule that never ends; facts, rules and the rest of the agenda stay.
    repl.line("(defrule spin (go) => (while (> 1 0)))");
    repl.line("(agenda)");
    repl.line("(watch rules)");
    let before = repl.prompts();
    repl.type_line("(run)");
    repl.wait_for("the runaway rule to fire", |s| s.contains("FIRE    1 spin"));
    repl.control('c');
    repl.wait_for("the prompt after the interrupt", |s| {
        s.lines().filter(|l| l.starts_with("CLIPS>")).count() == before + 1
            && s.ends_with("\nCLIPS>")
    });
    repl.line("(facts)");
    repl.line("(agenda)");
    repl.line("(run)");

    // Ctrl-C at the prompt drops the line; Ctrl-D leaves.
    repl.session.send("(asse").unwrap();
    repl.session.flush().unwrap();
    repl.wait_for("the typed text", |s| s.ends_with("(asse"));
    let before = repl.prompts();
    repl.control('c');
    repl.wait_for("a fresh prompt", |s| {
        s.lines().filter(|l| l.starts_with("CLIPS>")).count() == before + 1
    });
    assert_eq!(repl.text(), EXPECTED);
    repl.control('d');
    repl.session.exp_eof().expect("Ctrl-D ends the session");
    let status = repl.session.process().wait().unwrap();
    assert!(
        matches!(status, rexpect::process::WaitStatus::Exited(_, 0)),
        "{status:?}"
    );

    // The history was kept in the file the environment variable names.
    let saved = std::fs::read_to_string(&history).expect("the history file");
    assert!(saved.contains("(agenda)"), "{saved}");
    assert!(saved.contains("(deftemplate person"), "{saved}");
    assert!(saved.contains(":facts person age>10"), "{saved}");
    assert!(
        !saved.contains("(asse\n"),
        "a dropped line is not history: {saved}"
    );

    // The next session starts with that history: Up recalls the last commands.
    let mut repl = Repl::start(&history);
    repl.session.send("\x1b[A\x1b[A").unwrap();
    repl.session.flush().unwrap();
    repl.wait_for("the recalled command", |s| s.ends_with("CLIPS> (agenda)"));
    repl.line("");
    repl.control('d');
    repl.session.exp_eof().expect("Ctrl-D ends the session");
    assert_eq!(
        repl.text(),
        concat!(
            "         clipsx ",
            env!("CARGO_PKG_VERSION"),
            " (CLIPS 6.4 compatible; :help for the REPL's commands)\n",
            "CLIPS> (agenda)\nCLIPS>"
        )
    );
    let _ = std::fs::remove_file(&history);
}
