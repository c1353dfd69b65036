(load* "data/r2.clp")
