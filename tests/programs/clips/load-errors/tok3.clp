(load* "data/tok3.clp")
