; funcall: builtins, deffunctions, names as strings, and its errors.
(deffunction add2 (?a ?b) (+ ?a ?b))
(printout t (funcall add2 1 2) " " (funcall sym-cat a b) crlf)
(printout t (funcall str-cat a (create$ b c) 1) crlf)
(printout t (funcall nope 1) crlf)
(printout t (funcall "+" 1 2) crlf)
(printout t (funcall 1 2) crlf)
