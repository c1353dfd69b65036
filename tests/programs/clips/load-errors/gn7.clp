(load* "data/gn7.clp")
