(defrule r8b (a ?x) => (loop-for-count (?i 1 3) (printout t ?i) (bad)))
(defrule r8c (a ?x) => (loop-for-count (?i 3) do (bad)))
