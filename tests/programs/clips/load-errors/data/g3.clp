"a string"
(deftemplate a (slot x))
