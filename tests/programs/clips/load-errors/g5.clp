(load* "data/g5.clp")
