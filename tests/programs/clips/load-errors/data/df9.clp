(deffunction f9 () (nofn))
(deffunction f10 ($?x) (nofn))
(deffunction f11 (?a ?a) 1)
(deffunction f12 (?a) (bind ?a 1) (return 1 2))
