(defrule r3 (a) (b))
