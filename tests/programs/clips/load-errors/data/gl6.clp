(defglobal ?*x* = )
