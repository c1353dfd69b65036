(defrule r (a) => (if (> 1 2) "multi
line"
  then))
