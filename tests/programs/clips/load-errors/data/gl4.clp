(defglobal MAIN ?*x* = 3 foo)
