; The I/O and multifield functions from rules and deffunctions: a report written with
; format to a file, read back line by line, then removed.
(deftemplate item (slot name) (slot price) (multislot tags))
(deffacts stock
   (item (name "widget") (price 2.5) (tags 2 1 3))
   (item (name "gadget") (price 10) (tags 9))
   (item (name "doohickey") (price 0.125) (tags)))
(deffunction cheaper (?a ?b) (> (fact-slot-value ?a price) (fact-slot-value ?b price)))
(defrule open-report
   (declare (salience 10))
   =>
   (open "io-in-rules.tmp" report "w"))
(defrule line
   ?f <- (item (name ?n) (price ?p) (tags $?t))
   =>
   (format report "%-10s|%8.3f|%s%n" ?n ?p (implode$ (sort > $?t))))
(defrule close-report
   (declare (salience -10))
   =>
   (close report)
   (open "io-in-rules.tmp" report)
   (bind ?line (readline report))
   (while (neq ?line EOF)
      (println "[" ?line "]")
      (bind ?line (readline report)))
   (close report)
   (remove "io-in-rules.tmp"))
(reset)
(run)
(deffunction names-by-price ()
   (bind ?names (create$))
   (foreach ?f (sort cheaper (find-all-facts ((?i item)) TRUE))
      (bind ?names (insert$ ?names (+ 1 (length$ ?names)) (fact-slot-value ?f name))))
   ?names)
(println (names-by-price))
(println (subseq$ (names-by-price) 2 3) " " (member$ "gadget" (names-by-price)))
