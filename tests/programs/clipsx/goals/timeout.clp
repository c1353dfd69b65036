; TIMEOUT-SUBGOAL: the clock starts when the parent is dispatched; a sub-goal still running
; after the timeout is FAILED with error TIMEOUT (its running action is interrupted, and
; completes no later); one that finishes in time completes the parent.
(load* "data/tasks.clp")
(defrule setup
  (not (goal))
  (not (setup-done))
  =>
  (assert (setup-done))
  (goal-tree-assert-timeout IN-TIME 5 (task Q1 work 2)))
(defrule too-slow
  (setup-done)
  (not (goal))
  (not (slow-done))
  =>
  (assert (slow-done))
  (goal-tree-assert-timeout TOO-SLOW 3 (task Q2 work 10)))
(reset)
(run)
(printout t "clock " (clock-now) ", actions left: " (length$ (find-all-facts ((?a plan-action)) TRUE)) crlf)
