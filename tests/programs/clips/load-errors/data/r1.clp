(defrule r1
  (a ?x)
  (b ?y&:(> ?y 3))
  =>
  (printout t ?x crlf)
  (foo ?x))
