(defrule l4 (a) ?f <- b =>)
