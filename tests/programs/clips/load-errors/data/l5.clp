(defrule l5 (a) (not ?f <- (b)) =>)
