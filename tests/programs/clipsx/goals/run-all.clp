; RUN-ALL-OF-SUBGOALS: sub-goals run one after another, highest priority first; the parent
; completes with the last, and fails as soon as one fails (the rest never run).
(load* "data/tasks.clp")
(defrule setup-success
  (not (goal))
  (not (done-success))
  =>
  (assert (done-success))
  (goal-tree-assert-run-all ALL-OK (task T1 work 1) (task T2 work 2) (task T3 work 1)))
(reset)
(run)
(printout t "clock " (clock-now) ", goals left: " (length$ (find-all-facts ((?g goal)) TRUE)) crlf)
(defrule setup-failure
  (done-success)
  (not (goal))
  (not (done-failure))
  =>
  (assert (done-failure))
  (goal-tree-assert-run-all ALL-FAIL (task U1 work 1) (task U2 fail 1) (task U3 work 1)))
(run)
(printout t "clock " (clock-now) ", goals left: " (length$ (find-all-facts ((?g goal)) TRUE)) crlf)
