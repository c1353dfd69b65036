(load* "data/g6.clp")
