(defrule tok2
   (b [inst] ?x $?y ? $? ~red&~blue|green :(> 1 2) =(+ 1 2) ?z&:(> ?z 1)|~4  ) 
   =>
   (printout t "s\\t\"q\n" 1.0e10 [inst] ?x $?y ?*g* MAIN::foo (nofn)))
