(load* "data/g3.clp")
