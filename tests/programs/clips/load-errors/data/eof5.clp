(deffacts d (a 1)
