(load* "data/l13.clp")
