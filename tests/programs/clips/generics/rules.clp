; generic functions called from rules: on the LHS in tests and on the RHS.
(defmethod describe ((?x INTEGER)) (str-cat "int:" ?x))
(defmethod describe ((?x SYMBOL)) (str-cat "sym:" ?x))
(defmethod describe (?x) (str-cat "other:" ?x))
(defmethod big ((?x NUMBER)) (> ?x 10))
(defmethod big (?x) FALSE)
(defrule show
   (item ?x)
   =>
   (printout t (describe ?x) crlf))
(defrule only-big
   (item ?x)
   (test (big ?x))
   =>
   (printout t "big " ?x crlf))
(defrule big-in-pattern
   (item ?x&:(big ?x))
   =>
   (printout t "pattern-big " ?x crlf))
(deffacts items (item 3) (item 30) (item abc) (item "s") (item 12.5))
(reset)
(run)
(defmethod describe ((?x STRING)) (str-cat "string:" ?x))
(assert (item "t"))
(run)
