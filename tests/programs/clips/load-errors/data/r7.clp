(defrule r7 (a ?x) => (if (> ?x 1) then (printout t 1) else (if (< ?x 5) then (x1) else (x2))))
