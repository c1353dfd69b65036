(defrule r2 "comment" (declare (salience 10)) ?f <- (a ?x) (not (b ?x)) (test (> ?x 1)) => (if (> ?x 1) then (printout t "hi" crlf) (bar 1 2) else (retract ?f)))
