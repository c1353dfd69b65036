(load* "data/dt4.clp")
