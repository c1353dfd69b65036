(load* "data/dt6.clp")
