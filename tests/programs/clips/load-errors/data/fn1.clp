(defrule r (a) => (3 4))
(defrule r (a) => ())
(defrule r (a) => (printout t (?x)))
