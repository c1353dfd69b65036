(load* "data/r5.clp")
