(load* "data/bin4.clp")
