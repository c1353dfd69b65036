(deftemplate a (slot x)) (deftemplate b (slot y))
(list-deftemplates)
(deftemplate foo (slot)) (deftemplate c (slot y))
(list-deftemplates)
