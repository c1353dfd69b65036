(load* "data/t8.clp")
