(defrule l13 (a) (not (logical (b))) =>)
