(defrule l6 (a ?x&) =>)
