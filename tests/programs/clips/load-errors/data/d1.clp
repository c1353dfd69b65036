(defrule d1 (declare (salience abc)) (a) =>)
