(defrule r9 (a ?x) => (switch ?x (case 1 then (printout t 1)) (case 2 then (bad2)) (default (x))))
