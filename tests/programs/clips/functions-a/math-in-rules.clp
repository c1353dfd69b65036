; Math errors inside rule actions and deffunctions stop them, as CLIPS reports.
(deffunction safe-log (?x) (printout t "before" crlf) (bind ?r (log ?x)) (printout t "after " ?r crlf) ?r)
(printout t (safe-log 1) crlf)
(printout t (safe-log 0) crlf)
(defrule r1 (n ?x) => (printout t "r1 " ?x " " (mod 10 ?x) crlf) (printout t "r1 done" crlf))
(defrule r2 (n ?x) => (printout t "r2 " (sqrt ?x) crlf))
(assert (n 0) (n 4) (n -1))
(run)
(printout t (eval "(safe-log 0)") crlf)
