(load* "data/h3.clp")
