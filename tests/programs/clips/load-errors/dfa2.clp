(load* "data/dfa2.clp")
