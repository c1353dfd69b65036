; modify from a rule with logical CEs: the changed fact's support is the rule's match, and nothing is asserted when the change took that match away.
(deftemplate foo (slot bar))
(defrule modify-with-logical
   (logical (something)
   ?f <- (foo (bar 1)))
  =>
   (printout t (modify ?f (bar TRUE)) crlf))
(defrule modify-after-logical
   (logical (other))
   ?f <- (foo (bar 2))
  =>
   (modify ?f (bar 3)))
(watch facts)
(assert (foo (bar 1)))
(assert (something))
(run)
(facts)
(assert (foo (bar 2)) (other))
(run)
(facts)
(retract 4)
(facts)
