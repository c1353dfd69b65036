(defglobal ?*x* = (+ 1 a))
