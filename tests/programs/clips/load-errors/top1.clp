(load* "data/top1.clp")
