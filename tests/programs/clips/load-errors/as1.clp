(load* "data/as1.clp")
