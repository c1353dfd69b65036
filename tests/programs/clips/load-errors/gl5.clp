(load* "data/gl5.clp")
