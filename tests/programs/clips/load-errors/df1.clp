(load* "data/df1.clp")
