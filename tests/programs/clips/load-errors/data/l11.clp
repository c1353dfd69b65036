(defrule l11 (a) (or (b) (not (c ?x) (d))) =>)
