(load* "data/df7.clp")
