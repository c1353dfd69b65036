(defrule h4 (a) => (if (> 1 2) (printout t 1)))
