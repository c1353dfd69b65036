; The RL spaces of the shipped RCLL domain (domains/rcll.clp, rcll/rl.clp): every grounding
; of its predicates over the fixed object universe (orders O1-O10, the stations, robots,
; complexities, station states, colours), the numeric features (game time, the RS slides,
; each order's window and production step) and the 46 actions, with the schema hash
; (pinned: policies/rcll was trained on exactly these names).
(load* "../../../../domains/rcll.clp")
(reset)
(rl-spaces)
