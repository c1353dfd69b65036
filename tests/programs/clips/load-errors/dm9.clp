(load* "data/dm9.clp")
