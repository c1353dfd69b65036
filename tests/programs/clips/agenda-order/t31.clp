(set-strategy breadth)
(assert (a 1) (b 1) (a 2))
(defrule o (or (a ?x) (b ?x)) =>)
(agenda)
