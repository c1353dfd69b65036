(deftemplate t8 (slot a (type)))
