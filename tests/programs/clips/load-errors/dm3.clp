(load* "data/dm3.clp")
