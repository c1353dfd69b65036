; A new closing join under an older join is primed from the left only: the shared
; sub-chain's existing matches never count for it (CLIPS's incremental reset), so B's not
; passes for f-1 although (b 1) (c 1) match, and later changes of those matches pass it by.
(assert (a 1) (b 1) (c 1) (a 2))
(defrule A (a ?x) (exists (b ?x) (c ?x)) =>)
(defrule B (a ?x) (not (and (b ?x) (c ?x))) =>)
(agenda)
(run)
(assert (c 2) (b 2))
(agenda)
(retract 3)
(agenda)
