(deftemplate t9 (slot a) b)
