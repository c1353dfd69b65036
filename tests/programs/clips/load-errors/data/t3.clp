(deftemplate t3 (slot a (range 5 1)))
