; A hashed left memory of more than 187 partial matches has grown to 187 buckets, each kept
; in its order (old buckets in turn): priming from it walks that table.
(set-strategy breadth)
(defglobal ?*s* = "")
(loop-for-count (?i 1 200) (assert (a (* ?i 7))))
(assert (b 0))
(defrule q (a ?x) (b ?x) =>)
(defrule r (a ?v) (b ?) => (bind ?*s* (str-cat ?*s* " " ?v)))
(run)
(printout t ?*s* crlf)
