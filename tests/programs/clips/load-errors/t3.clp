(load* "data/t3.clp")
