(defrule h3 (a) => (printout t (+ 1 abc)))
