(load* "data/dfa3.clp")
