(defrule d6 (declare (salience 100000)) =>)
