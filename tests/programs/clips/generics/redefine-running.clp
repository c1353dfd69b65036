; a running deffunction or generic function cannot be redefined (build from its own body).
(deffunction weird () (build "(deffunction weird () 2)"))
(printout t (weird) crlf)
(deffunction other () (build "(deffunction other2 () 2)"))
(printout t (other) " " (other2) crlf)
(defmethod gw () (build "(defmethod gw () 2)"))
(printout t (gw) crlf)
(defmethod gw2 () (build "(defgeneric gw2)"))
(printout t (gw2) crlf)
