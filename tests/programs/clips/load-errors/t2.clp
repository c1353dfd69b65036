(load* "data/t2.clp")
