; delayed-do-for-all-facts finds every fact set first, then runs the actions for each set
; whose facts all still exist: a set an earlier action retracted a fact of is passed over.
(deftemplate left (slot n))
(deftemplate right (slot n))
(deffacts pairs (left (n 1)) (left (n 2)) (right (n 10)) (right (n 20)))
(reset)
(delayed-do-for-all-facts ((?l left) (?r right)) TRUE
   (printout t ?l:n " " ?r:n crlf)
   (retract ?l ?r))
(facts)
(reset)
(delayed-do-for-all-facts ((?l left) (?r right)) (> ?r:n 10)
   (printout t "keep " ?l:n " " ?r:n crlf)
   (retract ?r))
(facts)
