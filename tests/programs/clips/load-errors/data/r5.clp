(deftemplate person (slot name) (multislot kids))
(defrule r5 (person (name ?n&~bob|joe) (kids $?k)) (c =(+ 1 2) ~red $? ?) => (bind ?x (+ 1 (* 2 (undefined-fn ?n)))))
