(load* "data/t11.clp")
