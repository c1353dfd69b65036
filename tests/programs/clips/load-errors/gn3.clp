(load* "data/gn3.clp")
