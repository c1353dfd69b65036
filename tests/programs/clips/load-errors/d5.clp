(load* "data/d5.clp")
