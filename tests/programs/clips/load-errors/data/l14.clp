(defrule l14 (a) b =>)
