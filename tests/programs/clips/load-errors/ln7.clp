(load* "data/ln7.clp")
