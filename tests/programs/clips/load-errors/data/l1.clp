(defrule l1 (not (b) (c)) =>)
