(defglobal ?*x* = 3 ?*y* 4)
