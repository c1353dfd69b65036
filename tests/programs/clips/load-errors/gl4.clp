(load* "data/gl4.clp")
