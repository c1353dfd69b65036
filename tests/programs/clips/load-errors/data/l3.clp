(defrule l3 (a) ?f (b) =>)
