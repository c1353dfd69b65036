(load* "data/df2.clp")
