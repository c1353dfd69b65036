(load* "data/h6.clp")
