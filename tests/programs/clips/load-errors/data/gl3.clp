(defglobal ?x = 3)
