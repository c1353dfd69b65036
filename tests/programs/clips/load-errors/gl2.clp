(load* "data/gl2.clp")
