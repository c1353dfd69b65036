(load* "data/gl1.clp")
