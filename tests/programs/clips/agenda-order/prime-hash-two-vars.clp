; A rule defined over existing facts is primed from an older sibling join's hashed left
; memory bucket by bucket: CLIPS's hash weighs the last unified variable 1, the one before
; it 509, ... (buckets mod 17: (a 1 1) 0, (a 1 5) 4, (a 1 2) 1).
(set-strategy breadth)
(assert (a 1 1) (a 1 5) (a 1 2) (b 0 0))
(defrule P (a ?x ?y) (b ?x ?y) =>)
(defrule Q (a ? ?) (b ? ?) =>)
(agenda)
