; A partial match that rules defined later were primed from: CLIPS copied it to their
; joins and terminals after it was made, so on retraction those newer copies go first
; (newest first), then the copies made with it (oldest successor first).
(watch activations)
(assert (a 1) (b 1) (a 2) (b 2))
(defrule R1 (a ?x) (b ?x) (c) =>)
(assert (c))
(defrule R2 (a ?x) (b ?x) =>)
(defrule R3 (a ?x) (b ?x) (not (d)) =>)
(defrule R4 (a ?x) (b ?x) (c) (not (e)) =>)
(assert (a 3) (b 3))
(retract 2)
(retract 7)
(agenda)
(exit)
