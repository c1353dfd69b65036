(defrule l7 (a &b) =>)
