; A test domain for the goal library: goals of class TASK run one action, a simulated
; skill of the given duration; action "fail" always fails, "stuck" never becomes executable.
(require goal-reasoning)
(defglobal ?*GOAL-SERIAL* = TRUE)
(deftemplate task-log (multislot events))
(deffacts task-executors
  (action-executor (action-name fail) (success-rate 0.0)))
(deffunction task (?id ?action ?duration)
  (assert (goal (id ?id) (class TASK) (mode FORMULATED) (is-executable TRUE)
                (params action ?action duration ?duration)))
  ?id)
(defrule task-expand
  ?g <- (goal (id ?id) (class TASK) (mode SELECTED) (params action ?a duration ?d))
  =>
  (assert (plan (id (sym-cat ?id -PLAN)) (goal-id ?id)))
  (assert (plan-action (id 1) (goal-id ?id) (plan-id (sym-cat ?id -PLAN)) (action-name ?a)
                       (duration ?d) (executable (if (eq ?a stuck) then FALSE else TRUE))
                       (precondition (if (eq ?a stuck) then never else none))))
  (modify ?g (mode EXPANDED)))
