(load* "data/dt5.clp")
