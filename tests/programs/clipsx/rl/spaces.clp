; The RL spaces of the shipped Blocksworld domain: 35 predicate groundings, the time
; feature and 80 tower actions, with their schema hash (pinned: a change of names changes
; it, and every trained policy would be refused).
(load* "../../../../domains/blocksworld.clp")
(reset)
(rl-spaces)
