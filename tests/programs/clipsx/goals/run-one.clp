; RUN-ONE-OF-SUBGOALS: highest priority first; a rejected sub-goal passes the turn on, the
; first to complete completes the parent; when all are rejected the parent is REJECTED.
; Sub-goals are rejected here because a resource they need is locked by someone else.
(load* "data/tasks.clp")
(deffacts held (resource-lock (resource arm) (owner someone-else)))
(defrule setup
  (not (goal))
  (not (setup-done))
  =>
  (assert (setup-done))
  (bind ?a (task R1 work 1))
  (bind ?b (task R2 work 2))
  (bind ?c (task R3 work 3))
  (do-for-fact ((?g goal)) (eq ?g:id R1) (modify ?g (required-resources arm)))
  (goal-tree-assert-run-one ONE ?a ?b ?c))
(defrule all-rejected
  (setup-done)
  (not (goal))
  (not (second-done))
  =>
  (assert (second-done))
  (bind ?a (task S1 work 1))
  (bind ?b (task S2 work 2))
  (do-for-all-facts ((?g goal)) (member$ ?g:id (create$ S1 S2)) (modify ?g (required-resources arm)))
  (goal-tree-assert-run-one ONE-REJECTED ?a ?b))
(reset)
(run)
(printout t "clock " (clock-now) crlf)
