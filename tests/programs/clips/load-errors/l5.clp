(load* "data/l5.clp")
