(defrule r (a été �) => )
