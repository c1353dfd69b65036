(defglobal ?*g* = 1)
(defrule tok3
   (b)
   =>
   (printout t "s\\t\"q\n" 1.0e10 [inst] ?*g* $?*g* MAIN::foo "" "a;b" crlf)(nofn))
