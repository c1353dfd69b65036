(load* "data/df6.clp")
