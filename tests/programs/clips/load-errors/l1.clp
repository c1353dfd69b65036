(load* "data/l1.clp")
