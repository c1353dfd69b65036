; (matches) of a rule whose first CE is a test, and of a not (and ...) that opens with one:
; the test stands as a pattern matched by * once something has passed it.
(defrule foo (test (> 3 4)) =>)
(defrule yak (test (< 3 4)) =>)
(defrule bar (a) (not (and (test (< 5 3)) (b))) (c) =>)
(defrule baz (a) (not (and (test (> 5 3)) (b))) (c) =>)
(matches foo)
(matches yak)
(matches bar)
(assert (a) (c))
(matches baz)
(matches baz succinct)
