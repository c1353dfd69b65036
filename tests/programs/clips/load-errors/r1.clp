(load* "data/r1.clp")
