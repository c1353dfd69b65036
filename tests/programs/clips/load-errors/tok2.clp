(load* "data/tok2.clp")
