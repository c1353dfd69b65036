(load* "data/r6.clp")
