(load* "data/dfa4.clp")
