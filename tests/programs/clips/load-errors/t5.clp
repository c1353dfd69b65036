(load* "data/t5.clp")
