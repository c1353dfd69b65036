(defglobal ?*x* = (/ 1 0))
(defglobal MAIN ?*y* 3)
