; Where the ERROR: echo ends when an action fails inside if, foreach, progn$, a query or while.
(deffunction f (?x)
 (if (= (nofn ?x) 0) then 1))
(deffunction g (?x) (= (nofn ?x) 0))
(deffunction h (?x) (foreach ?p ?x (if (= (nofn ?x) 0) then 1)))
(deftemplate a (slot x))
(deffunction h () (do-for-all-facts ((?f a)) TRUE (printout t (nofn ?x))))
(deffunction h2 () (progn$ (?v (create$ 1)) (printout t (nofn))))
(deffunction h3 () (while TRUE (printout t (nofn))))
