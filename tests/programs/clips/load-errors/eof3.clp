(load* "data/eof3.clp")
