; A single-field slot given one expression takes its value; a multifield value (from a
; function, a variable or an expansion) is an error, and so is a failing expression.
(deftemplate p (slot x) (multislot y) (slot z (default 0)))
(bind ?m (create$ a b))
(assert (p (x 1) (y 2 3) (z abc)))
(assert (p (x (create$ a b))))
(assert (p (x ?m)))
(assert (p (x $?m)))
(assert (p (x (str-cat a b)) (y $?m c)))
(assert (p (x (printout t "side effect" crlf))))
(assert (p (x (+ 1 a)) (y (create$ q r))))
(assert (p (x "s") (z (nth$ 1 ?m))))
(facts)
(defrule expand
  ?f <- (p (x 1))
  =>
  (bind ?v (create$ 7 8))
  (assert (p (x (length$ ?v)) (y ?v) (z (nth$ 2 ?v))))
  (modify ?f (x (create$ 9)))
  (modify ?f (x 10) (z (* 2 (nth$ 1 ?v)))))
(run)
(facts)
(exit)
