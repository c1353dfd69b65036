(load* "data/h2.clp")
