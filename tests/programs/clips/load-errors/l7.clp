(load* "data/l7.clp")
