(load* "data/dm5.clp")
