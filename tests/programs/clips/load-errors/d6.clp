(load* "data/d6.clp")
