; A not or exists CE made of tests alone is a test of the rule: an activation's basis
; shows no * for it, whatever the nesting.
(defrule after-a-pattern (item ?n) (not (test (> ?n 10))) =>)
(defrule exists-two-tests (item ?n) (exists (test (> ?n 0)) (test (< ?n 5))) =>)
(defrule double-negation (item ?n) (not (not (test (= ?n 2)))) (label ?l) =>)
(defrule not-and-tests (label ?l) (not (and (test (eq ?l x)) (test (eq ?l y)))) =>)
(defrule alone (exists (test (> 3 1))) =>)
(defrule with-a-pattern-inside (item ?n) (exists (and (label ?) (test (> ?n 1)))) =>)
(reset)
(assert (item 2) (label tag))
(agenda)
(assert (item 12))
(agenda)
