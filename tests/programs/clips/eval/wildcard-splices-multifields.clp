; A multifield argument is spliced into a wildcard parameter.
(deffunction f (?a $?rest) (printout t (length$ ?rest) " " ?rest crlf))
(f 1 (create$ a b c) d)
(f 1)
