; A modify that makes a fact equal to another (fact duplication off) retracts it; the trace
; shows the slots the modify changed.
(deftemplate pay (slot code) (slot processed))
(deffacts initial-data
   (pay (code A) (processed 1))
   (pay (code A) (processed 2)))
(defrule Secondary
   ?p <- (pay (processed ~TRUE))
   =>
   (printout t (modify ?p (processed TRUE)) crlf))
(reset)
(watch facts)
(watch rules)
(run)
(facts)
