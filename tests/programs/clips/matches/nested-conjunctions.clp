; (matches) of nested conjunctions: a forall, a (not (not (and ...))), a conjunction inside one.
(defrule rule-1
  (team ?x)
  (forall (player ?z ?x) (batted ?z) (pitched ?z))
  =>)
(matches rule-1)
(defrule foo (not (not (and (a) (b)))) =>)
(matches foo)
(defrule bar (a) (not (and (b) (not (and (c) (d))) (e))) =>)
(matches bar)
