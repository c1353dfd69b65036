(defrule l8 (a) (test) =>)
