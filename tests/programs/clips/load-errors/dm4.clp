(load* "data/dm4.clp")
