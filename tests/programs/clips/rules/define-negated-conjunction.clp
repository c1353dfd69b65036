; A rule with a not (and ...) defined while facts exist: its closing join is primed before
; its sub-chain, so the activation is made and then taken back, as in CLIPS.
; (An exists of several CEs defined this way gets no activation in CLIPS 6.4, a defect
; clipsx does not copy, so it is left out here.)
(defrule base (a) =>)
(assert (a) (b) (c))
(watch activations)
(defrule r1 (a) (not (and (b) (c))) =>)
(defrule r2 (not (and (b) (c))) =>)
(defrule r4 (not (and (not (b)) (c))) =>)
(reset)
(agenda)
(assert (a) (b) (c))
(agenda)
(retract 2)
(agenda)
