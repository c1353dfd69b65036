(load* "data/l6.clp")
