(deffunction f4 (?a) (+ ?a ?z))
