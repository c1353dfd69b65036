(load* "data/dfa1.clp")
