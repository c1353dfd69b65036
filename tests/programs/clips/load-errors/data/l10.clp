(defrule l10 (a) ("str") =>)
