(defrule d3 (declare (salience 10 20)) (a) =>)
