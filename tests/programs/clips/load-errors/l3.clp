(load* "data/l3.clp")
