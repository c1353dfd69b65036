; (clear) while a rule's actions or a deffunction run: the constructs are in use, CLIPS
; says so ([CONSTRCT1]) and the actions go on. And retract names what it takes.
(defrule sweep (dust ?d) => (printout t "sweeping " ?d crlf) (clear) (printout t "still here" crlf))
(deffunction tidy () (clear) (printout t "tidy went on" crlf))
(assert (dust 3))
(run)
(tidy)
(list-defrules)
(list-deffunctions)
(deffunction drop (?what) (retract ?what))
(drop banana)
(clear)
(list-defrules)
(retract ?never-bound)
