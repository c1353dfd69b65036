; CENTRAL-RUN-ALL-OF-SUBGOALS (the CX's central-run-all): once the parent is DISPATCHED,
; its executable FORMULATED sub-goals are candidates of the selector like root goals; the
; priority selector takes the highest first, interleaved with other root goals; COMPLETED
; when all completed, FAILED as soon as one failed (the rest stay FORMULATED and go with
; the tree).
(load* "data/tasks.clp")
(defglobal ?*GOAL-SERIAL* = FALSE)
(defrule setup
  (not (setup-done))
  =>
  (assert (setup-done))
  (task C1 work 2)
  (task C2 work 1)
  (task C3 work 1)
  (do-for-fact ((?g goal)) (eq ?g:id C2) (modify ?g (priority 5.0)))
  (task ROOT-TASK work 1)
  (do-for-fact ((?g goal)) (eq ?g:id ROOT-TASK) (modify ?g (priority 3.0)))
  (goal-tree-assert-central-run-all CENTRAL-OK C1 C2 C3))
(defrule failing-tree
  (setup-done)
  (not (goal))
  (not (fail-done))
  =>
  (assert (fail-done))
  (task F1 fail 1)
  (task F2 work 1)
  (do-for-fact ((?g goal)) (eq ?g:id F1) (modify ?g (priority 2.0)))
  (goal-tree-assert-central-run-all CENTRAL-FAIL F1 F2))
(reset)
(run)
(printout t "clock " (clock-now) " goals left " (length$ (find-all-facts ((?g goal)) TRUE)) crlf)
