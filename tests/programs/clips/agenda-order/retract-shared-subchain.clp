; Retracting a fact under a sub-chain join that two conjunctions share (N2's and P1's
; (c ?x) after (b ?x)): CLIPS passes P1's conjunction before N2's.
(set-strategy breadth)
(assert (b 1) (c 1) (b 2))
(defrule N2 (not (and (b ?x) (c ?x) (d))) =>)
(defrule P1 (b ?x) (not (and (c ?x) (b ?))) =>)
(assert (d))
(retract 2)
(agenda)
