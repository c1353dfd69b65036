(defgeneric g2)
(defmethod g2 ((?a INTEGER) (?b FOO)) (+ ?a ?b))
