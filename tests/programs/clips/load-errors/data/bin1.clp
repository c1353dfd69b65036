ÿş junk
(deftemplate a (slot x))
(list-deftemplates)
