(load* "data/ln2.clp")
