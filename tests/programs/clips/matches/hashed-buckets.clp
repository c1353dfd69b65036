; (matches) lists the partial matches of CEs 1 - k from the memory of the rule's next join:
; bucket by bucket when that join hashes it (on the values it unifies, the last first),
; newest first in each bucket; a conjunction's right memory oldest first.
(defrule r (a ?x ?y) (b ?y ?x) (c ?x) (not (and (d ?x) (e ?y))) =>)
(assert (a foo 1) (a 3 bar) (a 20 2.5) (a bar 3) (a 3 3) (a "s" x))
(assert (b 1 foo) (b bar 3) (b 2.5 20) (b 3 bar) (b 3 3) (b x "s"))
(assert (c foo) (c 3) (c 20) (c bar) (c "s"))
(assert (d 3) (d foo) (e bar) (e 1) (e 3))
(matches r)
