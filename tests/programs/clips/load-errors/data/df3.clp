(deffunction f3 "doc" ($?a ?b) (+ ?b 1))
