(load* "data/q1.clp")
