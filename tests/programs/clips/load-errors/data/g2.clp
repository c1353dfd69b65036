)
(deftemplate a (slot x))
