(defrule d4 (a) (declare (salience 1)) =>)
