(load* "data/l9.clp")
