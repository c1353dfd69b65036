; An or CE splits the rule into disjuncts, each matched separately.
(defrule either (or (a ?x) (b ?x)) => (printout t "either " ?x crlf))
(defrule both (or (and (a ?x) (c ?x)) (b ?x)) => (printout t "both " ?x crlf))
(assert (a 1))
(assert (b 2))
(assert (c 1))
(agenda)
(run)
