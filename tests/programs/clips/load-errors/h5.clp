(load* "data/h5.clp")
