; Rules with not, exists and negated conjunctions defined over existing facts: each new join
; is primed from its parent's matches (a new first join from the alpha memory), then the
; new pattern nodes see every fact again.
(set-strategy breadth)
(assert (a 1) (a 2) (a 3) (b 2) (c 1) (c 3))
(defrule old (a ?x) (c ?x) =>)
(defrule nn (a ?x) (not (b ?x)) =>)
(defrule ee (a ?x) (exists (c ?x)) =>)
(defrule n0 (not (b 7)) =>)
(defrule e0 (exists (c ?)) =>)
(defrule nand (a ?x) (not (and (b ?y) (c ?y))) =>)
(defrule nand2 (a ?x) (not (and (c ?x) (b ?))) =>)
(defrule ex2 (a ?x) (exists (c ?x) (b ?)) =>)
(defrule nn2 (a ?x) (not (b ?x)) (c ?) =>)
(agenda)
(assert (b 1))
(agenda)
(retract 4)
(agenda)
