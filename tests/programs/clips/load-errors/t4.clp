(load* "data/t4.clp")
