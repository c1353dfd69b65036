(deftemplate foo (slot a)) ; comment
(defrule bar
   (foo (b 1))
   =>)
