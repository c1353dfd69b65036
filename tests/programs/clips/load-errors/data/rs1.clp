(defrule r (a) => (nofn (deffacts x (a))))
