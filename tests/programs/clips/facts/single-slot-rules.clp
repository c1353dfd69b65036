; modify and duplicate in a rule's actions: a single-field slot of the pattern's template
; takes exactly one value that can be a single field ([TMPLTDEF2] when the rule is read);
; a multifield variable is left to the run.
(deftemplate p (slot x) (multislot y))
(defrule none ?f <- (p) => (modify ?f (x)))
(defrule two ?f <- (p) => (modify ?f (x 1 2)))
(defrule printed ?f <- (p) => (duplicate ?f (x (printout t "no"))))
(defrule made ?f <- (p) => (modify ?f (x (create$ a))))
(defrule asserted (p (y $?v)) => (assert (p (x $?v))))
(defrule spliced ?f <- (p (x 99) (y $?v)) => (duplicate ?f (x $?v)))
(defrule fine ?f <- (p (x 0) (y $?v)) => (modify ?f (x (length$ ?v)) (y $?v ?v)))
(defrule multi-ok ?f <- (p (x 2)) => (duplicate ?f (y (create$ a b)) (x (str-cat a))))
(rules)
(assert (p (x 0) (y a)))
(run)
(facts)
(exit)
