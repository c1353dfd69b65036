(load* "data/e3.clp")
