(load* "data/eof5.clp")
