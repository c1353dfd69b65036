(load* "data/t1.clp")
