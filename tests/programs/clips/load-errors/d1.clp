(load* "data/d1.clp")
