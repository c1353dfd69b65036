(load* "../../../../examples/family.clp")
(reset)
(run)
