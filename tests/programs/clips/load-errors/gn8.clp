(load* "data/gn8.clp")
