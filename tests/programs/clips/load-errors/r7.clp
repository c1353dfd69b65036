(load* "data/r7.clp")
