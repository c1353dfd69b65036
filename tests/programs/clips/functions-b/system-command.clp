; system joins its arguments into one shell command and answers its wait status (with no
; command, 1: a shell is there).
(printout t (system) " " (system "true") " " (system "exit" " 2") crlf)
(system 3)
