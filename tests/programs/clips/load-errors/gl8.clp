(load* "data/gl8.clp")
