(load* "data/fn1.clp")
