(load* "data/full1.clp")
