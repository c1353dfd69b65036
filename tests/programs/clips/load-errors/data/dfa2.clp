(deffacts d2 (a 1) b (c))
