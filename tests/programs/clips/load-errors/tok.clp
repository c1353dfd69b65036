(load* "data/tok.clp")
