(load* "data/l10.clp")
