; once a builtin is overloaded, its calls take any number of arguments: dispatch decides (no read-time arity check).
(defmethod + ((?a STRING)) (str-cat ?a "!"))
(printout t (+ "a") crlf)
(printout t (+ 1 2) crlf)
(+ 1)
(defmethod str-length ((?a STRING) (?b STRING)) (+ (str-length ?a) (str-length ?b)))
(printout t (str-length "ab" "cde") " " (str-length "x") crlf)
(str-length)
