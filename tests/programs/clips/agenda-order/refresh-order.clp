; refresh walks each disjunct's complete matches newest first, so the oldest match's new
; activation is the newest (on top under depth).
(defrule j (a ?x) (b ?y) =>)
(defrule o (or (a ?x) (b ?x)) =>)
(assert (a 1) (b 1) (a 2) (b 2))
(run)
(refresh j)
(refresh o)
(agenda)
(set-strategy breadth)
(agenda)
