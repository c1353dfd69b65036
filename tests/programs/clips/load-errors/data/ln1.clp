(defrule r (a)


)
