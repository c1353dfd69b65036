(defrule r (a) =>)
(matches r foo)
(printout t (matches r foo) crlf)
(matches)
