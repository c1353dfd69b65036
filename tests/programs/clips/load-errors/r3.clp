(load* "data/r3.clp")
