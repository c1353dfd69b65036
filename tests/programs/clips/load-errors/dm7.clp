(load* "data/dm7.clp")
