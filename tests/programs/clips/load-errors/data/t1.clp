(deftemplate t1 (slot a (type INTEGER) (default abc)))
