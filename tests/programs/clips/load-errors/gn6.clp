(load* "data/gn6.clp")
