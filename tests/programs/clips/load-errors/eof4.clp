(load* "data/eof4.clp")
