(defgeneric g1 "doc" extra)
