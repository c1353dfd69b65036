(printout t "before" crlf)
(deffunction incomplete (?x)
  (printout t ?x crlf)
