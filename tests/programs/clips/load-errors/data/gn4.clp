(defmethod g4 ((?a INTEGER)
    (?b)
    (c))
  (+ ?a ?b))
