(load* "data/h1.clp")
