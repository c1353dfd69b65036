(load* "data/ln4.clp")
