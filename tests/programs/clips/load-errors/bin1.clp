(load* "data/bin1.clp")
