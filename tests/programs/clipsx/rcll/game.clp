; One seeded RCLL game (domains/rcll.clp): three robots, the central agent, seed 1, the
; pre-2023 scoring table; the event log, the report and the final line.
(load* "../../../../domains/rcll.clp")
(reset)
(seed 1)
(bind ?*GOAL-SELECTOR* central)
(run)
