(deftemplate t6 (slot a (cardinality 1 2)))
