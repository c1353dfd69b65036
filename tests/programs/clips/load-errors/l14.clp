(load* "data/l14.clp")
