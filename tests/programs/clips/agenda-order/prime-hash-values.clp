; Priming from a hashed left memory follows CLIPS's hash of each kind of value: integers
; (absolute value), floats (their bytes), symbols and strings (their characters), and a
; multifield adds nothing; the new rule's activations come in the reverse of that walk.
(set-strategy breadth)
(defglobal ?*s* = "")
(assert (a -3) (a 2.5) (a "foo") (a foo) (a 3) (a -0.5) (a bar) (a "a b") (a 1e10) (a zz9))
(assert (b -3) (b 2.5) (b "foo") (b foo) (b 3) (b -0.5) (b bar) (b "a b") (b 1e10) (b zz9))
(defrule q (a ?x) (b ?x) =>)
(defrule r (a ?v) (b ?) => (bind ?*s* (str-cat ?*s* " " ?v)))
(run)
(printout t ?*s* crlf)
