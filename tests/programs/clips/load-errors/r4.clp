(load* "data/r4.clp")
