(deftemplate foo "c" [x])
