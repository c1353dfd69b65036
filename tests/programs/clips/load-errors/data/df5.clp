(deffunction f5 x (+ 1 2))
