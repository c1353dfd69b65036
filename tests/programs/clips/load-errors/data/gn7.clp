(defgeneric 7)
