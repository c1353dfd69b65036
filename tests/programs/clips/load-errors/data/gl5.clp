(defglobal NOPE ?*x* = 3)
