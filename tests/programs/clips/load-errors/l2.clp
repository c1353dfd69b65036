(load* "data/l2.clp")
