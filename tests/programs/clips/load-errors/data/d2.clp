(defrule d2 (declare (salience 10) (foo 1)) (a) =>)
