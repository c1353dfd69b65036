(load* "data/ld1.clp")
