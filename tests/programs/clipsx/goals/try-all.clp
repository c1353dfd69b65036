; TRY-ALL-OF-SUBGOALS: a failed sub-goal passes the turn on; the first to complete completes
; the parent; when every one failed the parent FAILED.
(load* "data/tasks.clp")
(defrule setup
  (not (goal))
  (not (setup-done))
  =>
  (assert (setup-done))
  (goal-tree-assert-try-all TRY (task A1 fail 1) (task A2 work 2) (task A3 work 1)))
(defrule all-fail
  (setup-done)
  (not (goal))
  (not (second-done))
  =>
  (assert (second-done))
  (goal-tree-assert-try-all TRY-FAIL (task B1 fail 1) (task B2 fail 1)))
(reset)
(run)
(printout t "clock " (clock-now) crlf)
