(deftemplate foo
   ;; comment
   (slot a)
   (slit b))
