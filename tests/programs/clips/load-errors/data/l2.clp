(defrule l2 (a) (and) =>)
