;;; deffunction-loop.clp -- the evaluator alone: a loop of builtin calls, a deffunction call
;;; and a global read and written on every turn (100,000 turns). Prints the sum.
(defglobal ?*s* = 0)
(deffunction modulo (?a ?b) (- ?a (* ?b (div ?a ?b))))
(deffunction spin (?n) (loop-for-count (?i 1 ?n) do (bind ?*s* (+ ?*s* (modulo (* ?i 7) 50)))))
(spin 100000)
(printout t ?*s* crlf)
(exit)
