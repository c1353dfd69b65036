; RUN-SUBGOALS-IN-PARALLEL: the sub-goals of the highest priority start together, the next
; batch once none is being selected, expanded or committed; after a failure or rejection the
; remaining FORMULATED ones are rejected, unless continue-on REJECTED (tolerates rejections)
; or FAILED (both); the outcome aggregates: FAILED over REJECTED over COMPLETED.
; A sub-goal is rejected here because a resource it needs is locked by someone else.
(load* "data/tasks.clp")
(deffacts held (resource-lock (resource arm) (owner someone-else)))
(deffunction two-batches (?class ?continue-on ?locked ?second ?third)
  (bind ?parent (goal-tree-assert-run-parallel ?class ?continue-on ?locked ?second ?third))
  (do-for-all-facts ((?g goal)) (member$ ?g:id (create$ ?locked ?second))
    (modify ?g (priority 2.0)))
  (do-for-fact ((?g goal)) (eq ?g:id ?locked) (modify ?g (required-resources arm)))
  ?parent)
(defrule setup
  (not (goal))
  (not (setup-done))
  =>
  (assert (setup-done))
  (goal-tree-assert-run-parallel PAR-OK NONE (task P1 work 2) (task P2 work 3) (task P3 work 1)))
(defrule stop-after-rejection
  (setup-done)
  (not (goal))
  (not (stop-done))
  =>
  (assert (stop-done))
  (two-batches PAR-STOP NONE (task P4 work 1) (task P5 work 2) (task P6 work 1)))
(defrule continue-after-rejection
  (stop-done)
  (not (goal))
  (not (continue-done))
  =>
  (assert (continue-done))
  (two-batches PAR-CONTINUE REJECTED (task P7 work 1) (task P8 work 2) (task P9 work 1)))
(defrule failure-wins
  (continue-done)
  (not (goal))
  (not (fail-done))
  =>
  (assert (fail-done))
  (goal-tree-assert-run-parallel PAR-FAIL FAILED (task P10 fail 1) (task P11 work 2)))
(reset)
(run)
(printout t "clock " (clock-now) crlf)
