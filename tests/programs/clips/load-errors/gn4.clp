(load* "data/gn4.clp")
