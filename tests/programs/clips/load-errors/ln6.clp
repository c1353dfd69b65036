(load* "data/ln6.clp")
