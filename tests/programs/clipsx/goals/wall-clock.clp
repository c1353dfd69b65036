; The same rules against the wall clock: (clock (mode WALL)) makes simulated actions take
; real time. Only the order of events is printed, not the times, which vary.
(load* "data/tasks.clp")
(defglobal ?*CLOCK-MODE* = WALL ?*GOAL-TRACE* = FALSE)
(deffacts work (goal (id W1) (class TASK) (mode FORMULATED) (is-executable TRUE) (params action work duration 0.05))
               (goal (id W2) (class TASK) (mode FORMULATED) (is-executable TRUE) (params action work duration 0.05)))
(defrule report-finished (goal (id ?id) (mode EVALUATED) (outcome ?o)) => (printout t ?id " " ?o crlf))
(reset)
(run)
(do-for-fact ((?c clock)) TRUE (printout t "mode " ?c:mode ", at least 0.1 s passed: " (>= ?c:now 0.1) crlf))
