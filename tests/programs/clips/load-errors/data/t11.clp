(deftemplate t11 (slot a b))
(deftemplate t12 (slot a (facet f 1 2)))
