(defrule h2 (a) => (printout t (str-length 1 2)))
