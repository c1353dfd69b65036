(load* "data/top2.clp")
