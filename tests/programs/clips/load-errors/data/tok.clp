(defrule tok
   ; a comment line
   (a   "s\\t\"q\n"    1.0e10 0.1 007 -3.50 +5 1. .5 1e-20 123456789012345678901 3.14159265358979323 abc-def <x> $x 2x -x =x)   ; trailing
   (b [inst] ?x $?y ? $? ~red&~blue|green ?*g* :(> 1 2)  ) 
   =>
   (printout t "s\\t\"q\n" 1.0e10 0.1 007 -3.50 [inst] ?x $?y ?*g* MAIN::foo (nofn)))
