//! An interrupt from another thread (the REPL's Ctrl-C) against a run of many short firings:
//! the firing under way completes and the run stops before the next, so facts and agenda are
//! as the last completed firing left them and `(run)` can carry on. The runtime's own tests
//! (`runtime/src/interrupt.rs`) cover the runaway firing; this one needs `assert` and `+`.

use clipsx_runtime::router::SharedCapture;
use std::time::Duration;

#[test]
fn an_interrupted_run_of_short_firings_stops_between_firings() {
    let mut env = clipsx_stdlib::environment();
    let out = SharedCapture::default();
    env.set_output(Box::new(out.clone()));
    // Each firing works a while (a few thousand steps, far fewer than the grace), then
    // retracts the counter and asserts the next one: one fact, one activation.
    assert!(env.load_str(
        "(deffacts start (count 0))\n\
         (defrule step ?f <- (count ?n) =>\n\
           (loop-for-count (?i 1000) do (bind ?x ?i))\n\
           (retract ?f) (assert (count (+ ?n 1))))",
    ));
    env.reset();
    let handle = env.interrupt_handle();
    let watcher = {
        let out = out.clone();
        std::thread::spawn(move || {
            // Wait until the run is under way (the watch trace shows firings), then stop it.
            // The wait gives up after a minute only so that a broken test cannot hang.
            for _ in 0..60_000 {
                if out.0.lock().unwrap().contains("FIRE   50 step") {
                    break;
                }
                std::thread::sleep(Duration::from_millis(1));
            }
            handle.interrupt();
        })
    };
    env.watch_mut().rules = true;
    let fired = env.run(None);
    watcher.join().unwrap();
    env.watch_mut().rules = false;
    let text = out.take();
    assert!(fired >= 50, "{fired}");
    assert_eq!(text.matches("[CLIPSX10]").count(), 1, "{text}");
    assert!(
        !text.contains("PRCCODE4"),
        "no firing was cut short: {text}"
    );
    // Exactly the state `fired` complete firings leave: the counter at `fired`, its
    // activation waiting.
    assert_eq!(env.facts().len(), 1);
    assert_eq!(env.agenda().len(), 1);
    env.clear_interrupt();
    assert_eq!(env.run(Some(1)), 1);
    assert!(
        env.load_str("(defrule seen (declare (salience 10)) (count ?n) => (printout t ?n crlf))")
    );
    assert_eq!(env.run(Some(1)), 1);
    assert_eq!(out.take(), format!("{}\n", fired + 1));
}
