(deffunction f2 (?a b) (+ ?a 1))
