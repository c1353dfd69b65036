; CLIPS's incremental reset walks the facts through the new pattern nodes and their
; ancestors; an ancestor that ends an older pattern stores each fact again, so that
; pattern's joins meet it twice (once per rule defined below it), until it is retracted.
(deftemplate t (slot s) (slot u) (slot w))
(set-strategy breadth)
(defrule R1 (z ?) (t (s 1)) =>)
(defrule Q (t (s 2)) =>)
(assert (t (s 1) (u 2) (w 3)) (t (s 2) (u 2)))
(defrule R2 (t (s 1) (u 2)) =>)
(defrule R3 (t (s 1) (u 2) (w 3)) =>)
(defrule R4 (t (u 2)) (z ?) =>)
(assert (z 1))
(agenda)
(matches R1)
(retract 1)
(agenda)
(assert (t (s 1)))
(agenda)
