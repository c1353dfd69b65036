(load* "data/g7.clp")
