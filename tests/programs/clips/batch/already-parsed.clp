; An attribute given twice.
(deftemplate a (slot x (type INTEGER) (type FLOAT)))
(deftemplate b (slot x (facet f 1) (facet f 2)))
