(load* "data/h7.clp")
