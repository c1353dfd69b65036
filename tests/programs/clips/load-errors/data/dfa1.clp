(deffacts d1 "doc" (a 1) (b ?x))
