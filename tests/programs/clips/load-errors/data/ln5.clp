(defrule r (a ?x) => (printout t ?y crlf))
