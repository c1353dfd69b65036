(defmethod g3 1 ((?a INTEGER (> ?a 1)) $?r) "doc" (+ ?a (nofn)))
