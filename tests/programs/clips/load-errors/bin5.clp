(load* "data/bin5.clp")
