; Join tests made only of earlier variables: ~?x, ?x&~?y, ?x&?y, ~$?m, in positive, not and
; exists patterns, and several equality tests on one pattern (a multi-variable index).
(deftemplate guest (slot name) (slot sex) (slot hobby))
(deftemplate pair (slot a) (slot b) (multislot tags))
(deffacts people
   (guest (name ann) (sex f) (hobby chess))
   (guest (name bob) (sex m) (hobby chess))
   (guest (name cid) (sex m) (hobby golf))
   (guest (name dee) (sex f) (hobby golf))
   (guest (name eve) (sex f) (hobby chess))
   (pair (a ann) (b bob) (tags x y))
   (pair (a bob) (b bob) (tags x y))
   (pair (a dee) (b cid) (tags z))
   (tags x y))
(defrule opposite
   (guest (name ?n1) (sex ?s) (hobby ?h))
   (guest (name ?n2) (sex ~?s) (hobby ?h))
   =>
   (printout t "opposite " ?n1 " " ?n2 crlf))
(defrule same-sex-other
   (guest (name ?n1) (sex ?s))
   (guest (name ?n2&~?n1) (sex ?s))
   =>
   (printout t "same " ?n1 " " ?n2 crlf))
(defrule self-pair
   (pair (a ?x) (b ?y))
   (guest (name ?z&?x&?y))
   =>
   (printout t "self " ?z crlf))
(defrule other-tags
   (tags $?t)
   (pair (a ?a) (tags ~$?t))
   =>
   (printout t "other-tags " ?a crlf))
(defrule unpaired
   (guest (name ?n) (hobby ?h))
   (not (pair (a ?n) (b ~?n)))
   =>
   (printout t "unpaired " ?n crlf))
(defrule has-partner
   (declare (salience -10))
   (guest (name ?n) (sex ?s) (hobby ?h))
   (exists (guest (name ~?n) (sex ~?s) (hobby ?h)))
   =>
   (printout t "partnered " ?n crlf))
(reset)
(run)
(assert (guest (name fay) (sex m) (hobby golf)))
(retract 3)
(run)
(agenda)
(exit)
