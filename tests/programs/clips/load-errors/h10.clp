(load* "data/h10.clp")
