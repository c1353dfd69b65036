(defrule d7 (declare salience) =>)
