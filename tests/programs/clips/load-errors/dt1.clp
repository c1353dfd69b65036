(load* "data/dt1.clp")
