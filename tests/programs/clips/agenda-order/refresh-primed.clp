; A rule primed from an older rule's matches holds them in the reverse of that rule's order
; (CLIPS copies them one by one to the head of its own memory), which refresh shows.
(defrule old (a ?x) =>)
(assert (a 1) (a 2) (a 3))
(defrule new1 (a ?y) =>)
(run)
(refresh new1)
(agenda)
