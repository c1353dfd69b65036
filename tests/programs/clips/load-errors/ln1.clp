(load* "data/ln1.clp")
