(load* "data/l11.clp")
