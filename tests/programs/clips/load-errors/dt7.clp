(load* "data/dt7.clp")
