(load* "data/g4.clp")
