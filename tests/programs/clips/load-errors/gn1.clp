(load* "data/gn1.clp")
