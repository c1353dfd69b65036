; While (reset) retracts the facts, a rule with a leading not does not match again until the
; reset makes its match anew (no activation made and dropped in between).
(defrule foo (not (a)) =>)
(defrule bar (not (and (a) (b))) =>)
(defrule baz (not (a)) (test (> 1 0)) =>)
(watch activations)
(assert (a))
(assert (b))
(reset)
(assert (a) (b))
(reset)
