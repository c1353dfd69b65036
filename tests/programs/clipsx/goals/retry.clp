; RETRY-SUBGOAL: the sub-goal is tried again after a failure, up to max-tries; meta num-tries
; counts the tries. A flaky action (a host function) fails twice, then works; an action that
; always fails exhausts the tries. Bad parameters and two sub-goals fail the parent.
(load* "data/tasks.clp")
(defglobal ?*flaky-calls* = 0)
(deffunction flaky-skill (?action)
  (bind ?*flaky-calls* (+ ?*flaky-calls* 1))
  (printout t "flaky call " ?*flaky-calls* crlf)
  (> ?*flaky-calls* 2))
(deffacts executors (action-executor (action-name flaky) (function flaky-skill)))
(defrule report-tries
  (goal (id ?id) (sub-type RETRY-SUBGOAL) (mode FINISHED) (meta $? num-tries ?n $?))
  =>
  (printout t ?id " took " ?n " tries" crlf))
(defrule setup
  (not (goal))
  (not (setup-done))
  =>
  (assert (setup-done))
  (goal-tree-assert-retry RETRY-OK 3 (task F1 flaky 1)))
(defrule exhaust
  (setup-done)
  (not (goal))
  (not (exhaust-done))
  =>
  (assert (exhaust-done))
  (goal-tree-assert-retry RETRY-EXHAUSTED 2 (task F2 fail 1)))
(defrule misuse
  (exhaust-done)
  (not (goal))
  (not (misuse-done))
  =>
  (assert (misuse-done))
  (goal-tree-assert-retry RETRY-BAD 0 (task F3 work 1))
  (goal-tree-assert RETRY-SUBGOAL RETRY- RETRY-TWO (create$ max-tries 2)
                    (create$ (task F4 work 1) (task F5 work 1)) FALSE))
(reset)
(run)
(printout t "clock " (clock-now) crlf)
