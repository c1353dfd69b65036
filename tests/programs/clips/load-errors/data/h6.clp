(defrule h6 (a) => foo (bar))
