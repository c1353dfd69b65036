(load* "data/l4.clp")
