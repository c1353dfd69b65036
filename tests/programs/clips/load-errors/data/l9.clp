(defrule l9 (a) (test (> 1 2) (b)) =>)
