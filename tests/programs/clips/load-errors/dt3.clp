(load* "data/dt3.clp")
