(defmethod g8 "the doc" ((?a INTEGER) ?b) (nofn))
(defmethod g9 5 "doc" (?a (?b STRING SYMBOL) ($?c NUMBER)) (nofn))
(defmethod g10 ((?a INTEGER) (?b INTEGER (> ?a ?b) extra)) 1)
(defmethod g13 (?x) (nofn))
