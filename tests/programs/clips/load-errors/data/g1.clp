foo
(deftemplate a (slot x))
