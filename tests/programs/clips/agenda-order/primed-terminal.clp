; A terminal primed from an older rule's holds the copies reversed, after the matches made
; later: (matches), refresh and a third rule primed from it all walk it that way.
(set-strategy breadth)
(defrule old (a ?x) (b ?y) =>)
(assert (a 1) (a 2) (b 1) (a 3))
(defrule new (a ?p) (b ?q) =>)
(assert (a 4))
(matches new)
(defrule third (a ?) (b ?) =>)
(agenda)
(run)
(refresh new)
(refresh third)
(agenda)
