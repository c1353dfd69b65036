;;; family.clp: a small rule program for clipsx (and CLIPS 6.4: the output is the same).
;;; Run it with:  clipsx run examples/family.clp

(deftemplate person "Someone in the family tree."
  (slot name (type SYMBOL))
  (slot parent (type SYMBOL) (default none))
  (slot generation (type INTEGER) (default 0)))

(deftemplate ancestor (slot of) (slot is))

(deffacts family
  (person (name ada))
  (person (name ben) (parent ada))
  (person (name cleo) (parent ada))
  (person (name dan) (parent ben))
  (person (name eve) (parent dan)))

;; Every parent is an ancestor ...
(defrule parent-is-ancestor
  (person (name ?child) (parent ?p&~none))
  =>
  (assert (ancestor (of ?child) (is ?p))))

;; ... and so is every ancestor's parent.
(defrule ancestor-of-ancestor
  (ancestor (of ?x) (is ?a))
  (person (name ?a) (parent ?p&~none))
  =>
  (assert (ancestor (of ?x) (is ?p))))

;; Generations count down from the root of the tree.
(defrule number-generations
  (declare (salience -10))
  ?c <- (person (name ?n) (parent ?p&~none) (generation 0))
  (person (name ?p) (generation ?g))
  (not (person (name ?p) (parent ?pp&~none) (generation 0)))
  =>
  (modify ?c (generation (+ ?g 1))))

(defrule report-childless
  (declare (salience -20))
  (person (name ?n) (generation ?g))
  (not (person (parent ?n)))
  =>
  (printout t ?n " (generation " ?g ") has no children" crlf))

(defrule report-ancestors
  (declare (salience -30))
  (person (name ?n))
  (exists (ancestor (of ?n)))
  =>
  (bind ?all (create$))
  (do-for-all-facts ((?a ancestor)) (eq ?a:of ?n) (bind ?all (create$ ?all ?a:is)))
  (printout t ?n "'s ancestors: " ?all crlf))
