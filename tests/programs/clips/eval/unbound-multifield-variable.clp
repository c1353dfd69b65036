; an unbound $?x is ?x in messages except as a whole command; functions still check an unbound multifield argument; expand$ outside an argument list.
(printout t $?z crlf)
(length$ $?z)
(progn $?z)
$?z
(create$ a $?z)
(if $?z then 1)
(expand$ $?a)
(printout t (expand$ $?a) crlf)
