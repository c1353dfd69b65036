(deffunction f7 (?a) (+ ?a 1) ) )
