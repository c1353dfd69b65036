//! The host's limits and the interrupt, through the whole function library: each stops a
//! runaway program with a message, and the environment stays usable and consistent.

use clipsx::runtime::limits::Limits;
use clipsx::runtime::router::SharedCapture;
use clipsx::Value;
use std::time::Duration;

fn environment() -> (clipsx::RawEnvironment, SharedCapture) {
    let mut env = clipsx::Environment::new();
    let out = SharedCapture::default();
    env.set_output(Box::new(out.clone()));
    (env, out)
}

fn count(env: &mut clipsx::RawEnvironment, query: &str) -> i64 {
    match env.eval_str(query) {
        Some(Value::Integer(n)) => n,
        other => panic!("{query} gave {other:?}"),
    }
}

#[test]
fn max_facts_refuses_the_assert_beyond_it_and_keeps_the_rest() {
    let (mut env, out) = environment();
    env.set_limits(Limits {
        max_facts: Some(3),
        ..Limits::default()
    });
    assert!(env.load_str("(defrule grow (n ?x) => (assert (n (+ ?x 1))))"));
    env.eval_str("(assert (n 0))");
    env.run(None);
    let text = out.take();
    assert!(
        text.contains("[CLIPSX30] Cannot assert another fact: the fact base holds the host's limit of 3 facts."),
        "{text}"
    );
    assert!(text.contains("[PRCCODE4] Execution halted during the actions of defrule 'grow'."));
    assert_eq!(env.facts().len(), 3);
    // An identical fact adds nothing, so it still fits; a retraction makes room.
    assert!(matches!(
        env.eval_str("(assert (n 1))"),
        Some(Value::Fact(_))
    ));
    env.eval_str("(retract 1)");
    assert!(matches!(
        env.eval_str("(assert (other))"),
        Some(Value::Fact(_))
    ));
    assert_eq!(out.take(), "");
    // duplicate and assert-string are held to the same limit.
    env.eval_str("(deftemplate t (slot a))");
    assert_eq!(
        env.eval_str("(assert-string \"(more)\")"),
        Some(Value::boolean(false))
    );
    assert!(out.take().contains("[CLIPSX30]"));
    assert_eq!(env.facts().len(), 3);
}

#[test]
fn max_firings_per_run_stops_an_endless_run_and_the_next_run_goes_on() {
    let (mut env, out) = environment();
    env.set_limits(Limits {
        max_firings_per_run: Some(100),
        ..Limits::default()
    });
    assert!(env.load_str(
        "(defglobal ?*n* = 0)
         (defrule forever ?f <- (tick) => (retract ?f) (bind ?*n* (+ ?*n* 1)) (assert (tick)))"
    ));
    env.reset();
    env.eval_str("(assert (tick))");
    assert_eq!(env.run(None), 100);
    assert_eq!(
        out.take(),
        "[CLIPSX31] Run stopped after 100 rule firings (the host's limit).\n"
    );
    assert_eq!(count(&mut env, "?*n*"), 100);
    // The activation for the last asserted (tick) is still there.
    assert_eq!(
        count(&mut env, "(length$ (find-all-facts ((?f tick)) TRUE))"),
        1
    );
    assert_eq!(env.run(Some(5)), 5);
    assert_eq!(count(&mut env, "?*n*"), 105);
}

#[test]
fn deep_recursion_is_an_error_at_the_host_depth_not_a_stack_overflow() {
    let (mut env, out) = environment();
    env.set_limits(Limits {
        max_call_depth: 50,
        ..Limits::default()
    });
    assert!(env.load_str("(deffunction down (?n) (if (= ?n 0) then 0 else (+ 1 (down (- ?n 1)))))"));
    assert_eq!(env.eval_str("(down 40)"), Some(Value::Integer(40)));
    assert_eq!(out.take(), "");
    env.eval_str("(down 1000)");
    let text = out.take();
    assert!(
        text.starts_with("[CLIPSX1] Deffunction calls nested more than 50 deep (in 'down').\n"),
        "{text}"
    );
    // The default depth also holds far beyond what the thread's stack could take unaided.
    env.set_limits(Limits::default());
    env.eval_str("(down 1000000)");
    assert!(out.take().contains("[CLIPSX1]"));
    assert_eq!(env.eval_str("(down 10)"), Some(Value::Integer(10)));
}

#[test]
fn an_interrupt_from_another_thread_stops_run_and_keeps_the_last_firing() {
    let (mut env, out) = environment();
    assert!(env.load_str(
        "(defglobal ?*n* = 0)
         (defrule count ?f <- (tick ?i) => (retract ?f) (bind ?*n* (+ ?*n* 1)) (assert (tick (+ ?i 1))))"
    ));
    env.reset();
    env.eval_str("(assert (tick 0))");
    let handle = env.interrupt_handle();
    let stopper = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(50));
        handle.interrupt();
    });
    let fired = env.run(None);
    stopper.join().unwrap();
    assert!(fired > 0);
    assert!(out.take().contains("[CLIPSX10] Execution interrupted."));
    env.clear_interrupt();
    // Consistent: exactly one tick fact, numbered by the completed firings.
    let n = count(&mut env, "?*n*");
    assert_eq!(
        count(
            &mut env,
            "(nth$ 1 (fact-slot-value (nth$ 1 (find-all-facts ((?f tick)) TRUE)) implied))"
        ),
        n
    );
    assert_eq!(env.run(Some(3)), 3);
    assert_eq!(count(&mut env, "?*n*"), n + 3);
}
