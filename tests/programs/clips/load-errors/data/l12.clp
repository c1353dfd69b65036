(defrule l12 (a) (forall (b)) =>)
