(load* "data/d7.clp")
