(load* "data/h4.clp")
