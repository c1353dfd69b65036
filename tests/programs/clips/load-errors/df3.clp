(load* "data/df3.clp")
