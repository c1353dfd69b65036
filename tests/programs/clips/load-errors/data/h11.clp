(defrule h11 (a) => (if (> 1 2) then (printout t 1) else (printout t 2) else (x)))
