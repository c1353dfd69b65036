(load* "data/rs1.clp")
