(load* "data/eof2.clp")
