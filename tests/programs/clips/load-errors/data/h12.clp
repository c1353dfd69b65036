(defrule h12 (a) => (printout t ?*nog*))
