(defrule h8 (a) => (printout t 1) 3 "x")
(defrule h13 (a) => (printout t 1) =>)
