(defrule r (a) =>
 (
 nofn
 1))
