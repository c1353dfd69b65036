(load* "data/r9.clp")
