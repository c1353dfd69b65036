(defmethod g5 abc ((?a)) 1)
