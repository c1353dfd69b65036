(defrule d5 (declare (auto-focus maybe)) =>)
