(load* "data/gn2.clp")
