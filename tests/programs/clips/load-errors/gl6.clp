(load* "data/gl6.clp")
