; A fact whose field fails to evaluate is asserted all the same: a failing single-field
; slot holds the failed call's value, multifield slots (and an ordered fact's fields) are
; left empty, and assert stops after it.
(deftemplate box
   (slot label (default none))
   (slot size (default 3))
   (multislot tags (default spare))
   (slot stamp (default-dynamic (+ 40 2))))
(deffunction try-assert ()
   (assert (crate 5 (div 9 0) 6) (after-crate))
   (printout t "not reached" crlf))
(try-assert)
(deffunction try-box ()
   (assert (box (label (/ 1 0)) (size (* 2 5)) (tags a b)))
   (printout t "not reached" crlf))
(try-box)
(deffunction try-tags ()
   (assert (box (tags x (/ 2 0) y) (label tagged)))
   (printout t "not reached" crlf))
(try-tags)
(deffunction try-middle ()
   (assert (first 1) (second (sqrt -1)) (third 3)))
(try-middle)
(facts)
; An assert with no fact at all is a syntax error naming the assert command.
(deffunction none () (assert))
(defrule none-either => (assert))
