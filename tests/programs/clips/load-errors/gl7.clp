(load* "data/gl7.clp")
