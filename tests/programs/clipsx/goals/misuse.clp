; A domain that misuses the library: a goal of a class never declared and a goal missing a
; parameter its class declares are rejected with an error naming the goal and the problem;
; a selected goal that no rule expands is rejected too. The other goals run.
(load* "data/tasks.clp")
(deffacts classes
  (goal-class (class TASK) (param-names action duration))
  (goal-class (class PICK) (param-names object place)))
(defrule setup
  (not (setup-done))
  =>
  (assert (setup-done))
  (assert (goal (id WHAT) (class NO-SUCH-CLASS) (mode FORMULATED) (is-executable TRUE)))
  (assert (goal (id HALF) (class PICK) (mode FORMULATED) (is-executable TRUE)
                (params object cup)))
  (assert (goal (id PICK-CUP) (class PICK) (mode FORMULATED) (is-executable TRUE)
                (params object cup place table)))
  (task FINE work 1))
(reset)
(run)
(printout t "clock " (clock-now) ", goals left: " (length$ (find-all-facts ((?g goal)) TRUE)) crlf)
