(load* "data/g1.clp")
