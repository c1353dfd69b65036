(load* "data/gl3.clp")
