(load* "data/eofx.clp")
