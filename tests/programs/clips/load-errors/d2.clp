(load* "data/d2.clp")
