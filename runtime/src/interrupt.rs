//! Stopping a running engine from outside: an [`InterruptHandle`] that another thread (a
//! console's Ctrl-C handler, a host's watchdog) uses to stop `(run)` or a runaway expression.
//!
//! A request is checked by `run` before each rule firing and by the evaluator at every step,
//! so a rule that loops forever inside its actions stops too. It holds until the host clears
//! it: while it is set every evaluation fails at once and `run` fires nothing, so whatever
//! catches errors on the way out (a rule's actions, a batch file), the interrupted command
//! unwinds completely. The first check that sees a request reports it once, as
//! `[CLIPSX10] Execution interrupted.`.
//!
//! What is left afterwards is consistent: a rule firing when the request comes is given
//! [`FIRING_GRACE_STEPS`] more evaluation steps to finish, so `run` normally stops between
//! firings, with facts, agenda and rules as the last completed firing left them. Only a
//! firing that is itself runaway (an endless `while` in its actions) is cut inside its
//! actions; it then ends as an error in its actions ends (the activation is gone, what the
//! actions did before the stop stays). The environment is usable once the request is cleared.

use crate::env::Environment;
use clipsx_lang::diagnostic::ErrorId;
use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Arc;

/// How many more evaluation steps a rule firing under way gets to finish after an interrupt
/// request (a few milliseconds of work), before it is cut inside its actions.
pub const FIRING_GRACE_STEPS: u64 = 1_000_000;

const CLEAR: u8 = 0;
const REQUESTED: u8 = 1;
const REPORTED: u8 = 2;

/// A shareable switch that stops an environment's evaluation. Cloning gives another handle
/// to the same switch; it is `Send + Sync`, so a signal handler's thread can hold one.
#[derive(Clone, Debug, Default)]
pub struct InterruptHandle(Arc<AtomicU8>);

impl InterruptHandle {
    /// Asks the environment to stop what it is running, as soon as it next checks.
    pub fn interrupt(&self) {
        // Keep REPORTED if the request was already seen, so it is reported once.
        let _ = self
            .0
            .compare_exchange(CLEAR, REQUESTED, Ordering::SeqCst, Ordering::SeqCst);
    }

    /// Withdraws the request: the environment runs normally again.
    pub fn clear(&self) {
        self.0.store(CLEAR, Ordering::SeqCst);
    }

    /// True while a request stands (seen or not yet).
    pub fn is_interrupted(&self) -> bool {
        self.0.load(Ordering::Relaxed) != CLEAR
    }

    /// True when a request stands; the first call that sees it also returns `first`.
    fn check(&self) -> Option<bool> {
        match self.0.load(Ordering::Relaxed) {
            CLEAR => None,
            _ => Some(
                self.0
                    .compare_exchange(REQUESTED, REPORTED, Ordering::SeqCst, Ordering::SeqCst)
                    .is_ok(),
            ),
        }
    }
}

impl Environment {
    /// A handle that stops this environment's `run` and evaluation from any thread.
    pub fn interrupt_handle(&self) -> InterruptHandle {
        self.interrupt.clone()
    }

    /// Withdraws an interrupt request (the same as `interrupt_handle().clear()`).
    pub fn clear_interrupt(&mut self) {
        self.interrupt.clear();
        self.interrupt_noticed_at = None;
    }

    /// The evaluator's check: as [`Environment::interrupted`], except that inside a rule's
    /// actions the request waits up to [`FIRING_GRACE_STEPS`] steps for the firing to end.
    pub(crate) fn interrupted_in_eval(&mut self) -> bool {
        // The evaluator's hot path: one atomic load when no request stands. (When the
        // request was noticed is forgotten by `clear_interrupt` and at the start of `run`.)
        if !self.interrupt.is_interrupted() {
            return false;
        }
        if self.in_actions {
            let noticed = *self.interrupt_noticed_at.get_or_insert(self.steps);
            if self.steps.saturating_sub(noticed) < FIRING_GRACE_STEPS {
                return false;
            }
        }
        self.interrupted()
    }

    /// True when an interrupt request stands; the first check that sees it prints
    /// `[CLIPSX10]`. Called by `run` between firings and by the evaluator at each step.
    pub(crate) fn interrupted(&mut self) -> bool {
        match self.interrupt.check() {
            None => false,
            Some(first) => {
                if first {
                    self.error(ErrorId::CLIPSX_INTERRUPTED, "Execution interrupted.");
                }
                true
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use crate::router::SharedCapture;
    use crate::Environment;
    use clipsx_lang::ast::{Expr, ExprKind, Literal, While};
    use std::time::Duration;

    /// `(while TRUE)`, built without the reader (the evaluator's tests use it too).
    pub(crate) fn forever() -> Expr {
        Expr {
            kind: ExprKind::While(Box::new(While {
                condition: Expr {
                    kind: ExprKind::Literal(Literal::Symbol("TRUE".into())),
                    span: Default::default(),
                },
                body: Vec::new(),
            })),
            span: Default::default(),
        }
    }

    /// Interrupts from another thread once `marker` has been printed (at once when it is
    /// empty). The wait gives up after a minute only so that a broken test cannot hang.
    fn interrupt_after(
        env: &Environment,
        out: &SharedCapture,
        marker: &'static str,
    ) -> std::thread::JoinHandle<()> {
        let handle = env.interrupt_handle();
        let out = out.clone();
        std::thread::spawn(move || {
            for _ in 0..60_000 {
                if out.0.lock().unwrap().contains(marker) {
                    break;
                }
                std::thread::sleep(Duration::from_millis(1));
            }
            handle.interrupt();
        })
    }

    #[test]
    fn another_thread_stops_a_runaway_expression() {
        let mut env = Environment::new_raw();
        let out = SharedCapture::default();
        env.set_output(Box::new(out.clone()));
        let t = interrupt_after(&env, &out, "");
        assert!(env.eval(&forever(), &mut crate::Frame::new()).is_err());
        t.join().unwrap();
        assert_eq!(out.take().matches("[CLIPSX10]").count(), 1);
        assert!(env.interrupt_handle().is_interrupted());
        env.clear_interrupt();
        let one = Expr {
            kind: ExprKind::Literal(Literal::Integer(1)),
            span: Default::default(),
        };
        assert_eq!(
            env.eval(&one, &mut crate::Frame::new()),
            Ok(crate::Value::Integer(1))
        );
    }

    #[test]
    fn another_thread_stops_a_runaway_run_and_the_environment_stays_usable() {
        let mut env = Environment::new_raw();
        let out = SharedCapture::default();
        env.set_output(Box::new(out.clone()));
        // The raw environment has no functions: `while` is a special form of the reader.
        env.functions_mut().special_form("while");
        let loaded = env.load_str(
            "(deffacts start (go) (other))\n\
             (defrule spin (go) => (while TRUE))\n\
             (defrule calm (declare (salience -1)) (other) =>)",
        );
        assert!(loaded, "{}", out.take());
        env.reset();
        let facts_before = env.facts().len();
        env.watch_mut().rules = true;
        let t = interrupt_after(&env, &out, "FIRE    1 spin");
        assert_eq!(env.run(None), 1, "the runaway rule fired and was stopped");
        t.join().unwrap();
        let text = out.take();
        assert!(text.contains("[CLIPSX10]"), "{text}");
        assert!(text.contains("'spin'"), "{text}");
        // Facts and rules are kept; the other activation was not fired.
        assert_eq!(env.facts().len(), facts_before);
        assert_eq!(env.rules().len(), 2);
        assert_eq!(env.agenda().len(), 1);
        // While the request stands nothing fires; once cleared, the rest runs.
        assert_eq!(env.run(None), 0);
        env.clear_interrupt();
        assert_eq!(env.run(None), 1);
        assert!(env.agenda().is_empty());
    }

    #[test]
    fn a_request_is_reported_once_and_holds_until_cleared() {
        let mut env = Environment::new_raw();
        let out = SharedCapture::default();
        env.set_output(Box::new(out.clone()));
        let handle = env.interrupt_handle();
        handle.interrupt();
        assert!(env.interrupted());
        handle.interrupt();
        assert!(env.interrupted());
        assert_eq!(out.take().matches("[CLIPSX10]").count(), 1);
        handle.clear();
        assert!(!env.interrupted());
        assert_eq!(out.take(), "");
    }
}
