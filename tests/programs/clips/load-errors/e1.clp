(load* "data/e1.clp")
