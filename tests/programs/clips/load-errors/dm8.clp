(load* "data/dm8.clp")
