(load* "data/dt2.clp")
