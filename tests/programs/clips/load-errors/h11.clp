(load* "data/h11.clp")
