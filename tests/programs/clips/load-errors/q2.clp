(load* "data/q2.clp")
