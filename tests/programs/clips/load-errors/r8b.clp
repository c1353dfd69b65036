(load* "data/r8b.clp")
