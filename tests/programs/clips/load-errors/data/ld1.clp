(deftemplate ok (slot a))
(deftemplate foo (slot a) (slot))
(defrule r (a) => (foo))
(deffacts d (a))
