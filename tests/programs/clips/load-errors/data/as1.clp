(deftemplate p (slot n) (multislot k))
(defrule a1 ?f <- (p) => (assert (p (n 1) (k 1 2 3)) (x 1 (+ 2 3))) (modify ?f (n 2) (k)) (duplicate ?f (n (nofn))))
(deffacts d6 (p (n 1) (k a b)) (p (zz 1)))
(deffacts d7 (p (n 1 2)))
