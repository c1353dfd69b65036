(load* "data/l12.clp")
