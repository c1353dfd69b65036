; The lifecycle guard: a goal starts FORMULATED; a mode change that is not a legal
; transition is reported and undone; a goal dispatched without its resources goes back to
; COMMITTED; a dispatched leaf goal cannot be REJECTED. The run goes on after each.
(load* "data/tasks.clp")
(defrule setup
  (not (setup-done))
  =>
  (assert (setup-done))
  (assert (goal (id EARLY) (class TASK) (mode SELECTED) (is-executable FALSE)
                (params action work duration 1))))
(defrule jump-ahead
  "A misbehaving domain rule: FORMULATED straight to DISPATCHED."
  (setup-done)
  ?g <- (goal (id EARLY) (mode FORMULATED))
  (not (jumped))
  =>
  (assert (jumped))
  (modify ?g (mode DISPATCHED)))
(defrule dispatch-without-resources
  "Another one: dispatches a goal before its resources are acquired."
  (declare (salience 9450))
  (jumped)
  ?g <- (goal (id EARLY) (mode COMMITTED))
  (not (dispatch-tried))
  =>
  (assert (dispatch-tried))
  (modify ?g (mode DISPATCHED) (required-resources gripper)))
(defrule reject-while-running
  ?g <- (goal (id LATE) (mode DISPATCHED))
  (not (reject-tried))
  =>
  (assert (reject-tried))
  (modify ?g (mode FINISHED) (outcome REJECTED)))
(defrule second
  (jumped)
  (not (second-done))
  =>
  (assert (second-done))
  (task LATE work 1))
(defrule make-early-executable
  (jumped)
  ?g <- (goal (id EARLY) (mode FORMULATED) (is-executable FALSE))
  =>
  (modify ?g (is-executable TRUE)))
(reset)
(run)
(printout t "clock " (clock-now) ", goals left: " (length$ (find-all-facts ((?g goal)) TRUE)) crlf)
