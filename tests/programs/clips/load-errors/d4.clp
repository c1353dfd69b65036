(load* "data/d4.clp")
