(defrule r (a)
  =>
  (printout t "x" crlf)
