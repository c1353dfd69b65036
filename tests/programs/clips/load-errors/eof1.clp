(load* "data/eof1.clp")
