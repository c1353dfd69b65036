(load* "data/h8.clp")
