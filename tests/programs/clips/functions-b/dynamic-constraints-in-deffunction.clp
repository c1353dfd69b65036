; A dynamic constraint violation inside a deffunction: CLIPS halts it with the WARNING form
; of [PRCCODE4] (the violation sets only the evaluation-error flag).
(deftemplate u (slot w (type SYMBOL)))
(defglobal ?*s* = "str")
(set-dynamic-constraint-checking TRUE)
(deffunction b5 () (println "A" (assert (u (w ?*s*))) "B") (println "after"))
(b5)
(set-dynamic-constraint-checking FALSE)
