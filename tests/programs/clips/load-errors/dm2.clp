(load* "data/dm2.clp")
