(load* "data/gn5.clp")
