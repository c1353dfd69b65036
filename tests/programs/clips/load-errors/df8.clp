(load* "data/df8.clp")
