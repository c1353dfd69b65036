(load* "data/h12.clp")
