(load* "data/ln5.clp")
