; modify re-matches every pattern on the fact; a no-change modify does nothing.
(deftemplate counter (slot n))
(defrule count (declare (salience 10)) ?c <- (counter (n ?n&:(< ?n 3))) =>
   (printout t "n = " ?n crlf)
   (modify ?c (n (+ ?n 1))))
(defrule done ?c <- (counter (n 3)) => (printout t "done" crlf) (modify ?c (n 3)))
(watch facts)
(assert (counter (n 0)))
(run)
(facts)
