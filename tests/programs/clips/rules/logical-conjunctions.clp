; logical over an exists of several CEs: the derived fact lasts while the
; conjunction holds, whatever happens to the CEs after the logical ones.
(defrule pair-seen (logical (exists (a ?x) (b ?x))) (trigger ?) => (assert (pair-seen)))
(watch facts)
(reset)
(assert (a 1) (b 1) (a 2) (b 2) (trigger 1))
(run)
(retract 5)
(retract 1)
(retract 3)
(assert (a 4))
(assert (b 3))
(facts)
