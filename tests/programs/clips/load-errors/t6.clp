(load* "data/t6.clp")
