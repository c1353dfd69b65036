(load* "data/ln8.clp")
