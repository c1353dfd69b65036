; Defaults: dynamic multislots, ?DERIVE, expressions evaluated at definition, derived from types, ranges and cardinality.
(deftemplate z (multislot a (default-dynamic (gensym) x)) (slot b (default ?DERIVE)) (slot c (type FLOAT) (range 2.0 5.5)) (slot d (default (+ 1 2))) (multislot e (default (create$ 1 2) 3)) (slot f (type INTEGER) (default-dynamic 7)) (multislot g (type STRING) (cardinality 2 ?VARIABLE)))
(printout t (deftemplate-slot-default-value z a) (deftemplate-slot-default-value z b) (deftemplate-slot-default-value z c) (deftemplate-slot-default-value z d) (deftemplate-slot-default-value z e) (deftemplate-slot-default-value z f) (deftemplate-slot-default-value z g) crlf)
(printout t (deftemplate-slot-defaultp z b) (deftemplate-slot-defaultp z f) (deftemplate-slot-range z c) (deftemplate-slot-range z g) crlf)
(printout t (deftemplate-slot-defaultp z a) (deftemplate-slot-allowed-values z g) (deftemplate-slot-types z g) crlf)
