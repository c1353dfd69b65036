;;; plans.clp: running a dispatched goal's plan. Part of (require goal-reasoning).
;;;
;;; Sequential plans: the lowest-id FORMULATED action becomes PENDING once every other
;;; action is FORMULATED or FINAL; an executable PENDING action starts (a simulated skill
;;; that takes its duration of clock time, or a host function, per action-executor); it
;;; ends EXECUTION-SUCCEEDED (its operator's effects are applied, then FINAL) or
;;; EXECUTION-FAILED (then FAILED). The goal finishes COMPLETED when every action is FINAL,
;;; FAILED as soon as one is FAILED.

(defglobal
  ?*SALIENCE-ACTION-EXECUTION* = 200
  ?*SALIENCE-ACTION-STALLED* = -9000)

(defrule plan-action-select-next
  (declare (salience ?*SALIENCE-ACTION-EXECUTION*))
  (goal (id ?goal) (mode DISPATCHED) (committed-to ?plan))
  (plan (id ?plan) (goal-id ?goal))
  ?a <- (plan-action (goal-id ?goal) (plan-id ?plan) (id ?id) (state FORMULATED))
  (not (plan-action (goal-id ?goal) (plan-id ?plan) (id ?other&:(< ?other ?id)) (state ~FINAL)))
  (not (plan-action (goal-id ?goal) (plan-id ?plan) (state ~FORMULATED&~FINAL)))
  =>
  (modify ?a (state PENDING)))

(defrule plan-action-start
  (declare (salience ?*SALIENCE-ACTION-EXECUTION*))
  ?a <- (plan-action (action-name ?name) (state PENDING) (executable TRUE) (duration ?d))
  =>
  (bind ?now (clock-now))
  (bind ?function nil)
  (do-for-fact ((?e action-executor)) (eq ?e:action-name ?name) (bind ?function ?e:function))
  (if (neq ?function nil)
   then (bind ?result (funcall ?function ?a))
        (if (fact-existp ?a) then
          (modify ?a (start-time ?now) (end-time ?now)
                     (state (if (eq ?result FALSE) then EXECUTION-FAILED else EXECUTION-SUCCEEDED))))
   else (modify ?a (state RUNNING) (start-time ?now) (end-time (+ ?now ?d)))
        (clock-at (+ ?now ?d) ?name)))

(defrule plan-action-end
  "A simulated skill ends when the clock reaches its end time."
  (declare (salience ?*SALIENCE-ACTION-EXECUTION*))
  ?a <- (plan-action (action-name ?name) (state RUNNING) (end-time ?end))
  (clock (now ?now&:(>= ?now ?end)))
  =>
  (bind ?rate 1.0)
  (do-for-fact ((?e action-executor)) (eq ?e:action-name ?name) (bind ?rate ?e:success-rate))
  (if (or (>= ?rate 1.0) (< (/ (- (random 1 10000) 1) 10000.0) ?rate))
   then (modify ?a (state EXECUTION-SUCCEEDED))
   else (modify ?a (state EXECUTION-FAILED) (error-msg "the simulated skill failed"))))

(defrule plan-action-succeeded
  (declare (salience ?*SALIENCE-ACTION-EXECUTION*))
  ?a <- (plan-action (action-name ?op) (state EXECUTION-SUCCEEDED) (precondition ?g)
                     (param-names $?names) (param-values $?values))
  =>
  (domain-apply-effects ?op ?names ?values)
  (if (and (neq ?g nil) (neq ?g none)) then (domain-drop-grounding ?g))
  (modify ?a (state FINAL) (precondition none)))

(defrule plan-action-failed
  (declare (salience ?*SALIENCE-ACTION-EXECUTION*))
  ?a <- (plan-action (state EXECUTION-FAILED) (precondition ?g))
  =>
  (if (and (neq ?g nil) (neq ?g none)) then (domain-drop-grounding ?g))
  (modify ?a (state FAILED) (precondition none)))

(defrule plan-action-stalled
  "A PENDING action whose precondition does not hold fails once nothing else can happen."
  (declare (salience ?*SALIENCE-ACTION-STALLED*))
  ?a <- (plan-action (goal-id ?goal) (action-name ?name) (state PENDING) (executable FALSE))
  (not (plan-action (state RUNNING)))
  =>
  (modify ?a (state EXECUTION-FAILED)
             (error-msg (str-cat "the precondition of " ?name " does not hold"))))

(defrule plan-completed
  (declare (salience ?*SALIENCE-ACTION-EXECUTION*))
  ?g <- (goal (id ?goal) (mode DISPATCHED) (committed-to ?plan)
              (sub-type ?st&nil|SIMPLE))
  (plan (id ?plan) (goal-id ?goal))
  (not (plan-action (goal-id ?goal) (plan-id ?plan) (state ~FINAL)))
  =>
  (modify ?g (mode FINISHED) (outcome COMPLETED)))

(defrule plan-failed
  (declare (salience ?*SALIENCE-ACTION-EXECUTION*))
  ?g <- (goal (id ?goal) (mode DISPATCHED) (committed-to ?plan)
              (sub-type ?st&nil|SIMPLE))
  (plan (id ?plan) (goal-id ?goal))
  (plan-action (goal-id ?goal) (plan-id ?plan) (id ?id) (action-name ?name) (state FAILED)
               (error-msg ?msg))
  =>
  (modify ?g (mode FINISHED) (outcome FAILED) (error ACTION-FAILED ?name)
             (message (str-cat "action " ?id " (" ?name ") failed: " ?msg))))
