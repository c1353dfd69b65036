(load* "data/df6b.clp")
