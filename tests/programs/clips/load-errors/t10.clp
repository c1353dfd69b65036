(load* "data/t10.clp")
