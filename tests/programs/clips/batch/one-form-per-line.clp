; In a batch file only the first form of each line runs; the rest of the line is dropped.
(printout t "A" crlf) (printout t "B" crlf)
(deffunction f (?x)
  (* ?x 2)) (printout t "dropped" crlf)
(printout t (f 4) crlf)
(printout t "multi
line string" crlf)
   (printout t "indented" crlf)   ; a comment
; (printout t "commented out" crlf)
(printout t "last" crlf)
