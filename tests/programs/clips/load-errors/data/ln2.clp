(defrule r
  (logical (a))
  (b)
  (logical (c))
  =>
  (printout t "x"
  crlf)
  )
(deftemplate x (slot a))
