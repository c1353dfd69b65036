; Ordered facts asserted by rules, deffacts and deffunctions imply their templates when read.
(deftemplate t0)
(defrule r (zzz) => (assert (from-rhs)) (if TRUE then (assert (nested 1))))
(deffacts d (from-deffacts))
(deffunction f () (assert (from-fn)))
(list-deftemplates)
(assert (top))
(list-deftemplates)
