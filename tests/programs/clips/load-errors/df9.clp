(load* "data/df9.clp")
