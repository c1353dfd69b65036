(deftemplate a (slot x)))
(deftemplate b (slot x)) junk
(list-deftemplates)
