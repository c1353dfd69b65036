(load* "data/t9.clp")
