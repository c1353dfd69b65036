(load* "data/nolhs.clp")
