(defrule r8 (a ?x) => (loop-for-count (?i 1 3) do (printout t ?i) (bad)))
