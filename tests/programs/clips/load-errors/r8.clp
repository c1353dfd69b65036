(load* "data/r8.clp")
