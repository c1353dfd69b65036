; Priming copies an older sibling's left memory to the head of the new join's, one by one,
; so the new join holds them reversed; a later rule sharing the prefix copies from it.
(set-strategy breadth)
(defrule old (a ?x) (c) =>)
(assert (a 1) (a 2) (a 3))
(defrule new (a ?y) (b) =>)
(assert (b))
(assert (a 4))
(assert (b 2))
(defrule new2 (a ?y) (b ?) =>)
(agenda)
