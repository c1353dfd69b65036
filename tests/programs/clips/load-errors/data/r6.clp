(defrule r6 (a ?x) => (if (> ?x 1) then (if (< ?x 5) then (printout t (str-cat "a" (nofn 3)) crlf))))
