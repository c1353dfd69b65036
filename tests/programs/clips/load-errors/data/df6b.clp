(deffunction f6 (?a)
   (printout t ?a crlf)
