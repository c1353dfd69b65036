(defrule h1 (a) => (printout t (+ 1)))
