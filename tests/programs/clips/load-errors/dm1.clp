(load* "data/dm1.clp")
