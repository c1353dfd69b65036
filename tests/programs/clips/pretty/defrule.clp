; Conditional elements and constraints, as ppdefrule prints them back.
(deftemplate person (slot name) (slot age) (multislot kids))
(defrule patterns "every kind of field"
  (declare (salience 10) (auto-focus TRUE))
  ?f <- (person (name ?n&~bob|joe) (age ?a&:(> ?a 18)) (kids $?before ?k $?after))
  (numbers 1 -2 3.5 1e3 "str" [inst] ? $? =(+ 1 2) ~red|green&~blue)
  (test (neq ?n ?k))
  =>
  (printout t ?n " " ?a crlf))
(ppdefrule patterns)
(defrule nesting
  (logical (a ?x) (b ?x))
  (not (c ?x))
  (exists (d ?x) (e ?x))
  (forall (f ?y) (g ?y))
  (or (h) (and (i) (not (j))) (k))
  (and (l) (m))
  =>)
(ppdefrule nesting)
(defrule no-lhs => (printout t "fires once" crlf))
(ppdefrule no-lhs)
(defrule only-declare (declare (salience -5)) =>)
(ppdefrule only-declare)
(ppdefrule nosuch)
