(load* "data/l8.clp")
