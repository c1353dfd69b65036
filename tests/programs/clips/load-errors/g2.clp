(load* "data/g2.clp")
