(deffunction f1 (?a ?b)
   (bind ?c (+ ?a ?b))
   (if (> ?c 1) then (nofn ?c))
   ?c)
