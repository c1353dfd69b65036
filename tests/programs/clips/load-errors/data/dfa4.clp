(deftemplate p (slot x))
(deffacts d4 (p (y 1)))
