(defrule h10 (a) => (retract))
