(load* "data/d3.clp")
