(defrule r (a ) => )
