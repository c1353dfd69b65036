(defglobal ?*x* = 3
   ?*y* = (+ 1 (nofn 2)))
