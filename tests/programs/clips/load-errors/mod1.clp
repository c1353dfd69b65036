(load* "data/mod1.clp")
