(load* "data/top1l.clp")
