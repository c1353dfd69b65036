(load* "data/df4.clp")
