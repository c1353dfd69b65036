(defrule h7 (a) => (printout t 1) ) )
