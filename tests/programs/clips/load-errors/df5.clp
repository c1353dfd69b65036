(load* "data/df5.clp")
