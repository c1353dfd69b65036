; A template pattern that names more slots without testing them is the same pattern (one
; CLIPS pattern node and join): B and C share A's, and see the slots A never bound, for the
; facts that were there before them too.
(deftemplate p (slot s) (slot u) (slot w (default 0)) (multislot m))
(set-strategy breadth)
(defrule A (p (s ?x)) => (printout t "A " ?x crlf))
(assert (p (s 1) (u 2)) (p (s 3) (u 4) (w 5)))
(defrule B (p (u ?y) (s ?x)) => (printout t "B " ?x " " ?y crlf))
(defrule C (p (w ?w) (s ?x)) (q ?w) => (printout t "C " ?x " " ?w crlf))
(assert (q 5) (q 0))
(defrule D (p (s ?x) (u ?y) (w ?w)) => (printout t "D " ?x " " ?y " " ?w crlf))
(assert (p (s 6) (u 7) (w 8)))
(agenda)
(run)
