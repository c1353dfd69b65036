(defmethod g6 ((?a INTEGER) ?b) (+ ?a ?b) (zork))
