; The shipped Blocksworld domain, played by the priority selector from the all-on-table
; start, then by the random selector on a seeded random start.
(load* "../../../../domains/blocksworld.clp")
(reset)
(run)
(do-for-all-facts ((?f domain-fact)) TRUE
  (printout t "  " ?f:name " " (implode$ ?f:param-values) crlf))
(printout t "goals left: " (length$ (find-all-facts ((?g goal)) TRUE)) crlf)
(seed 4)
(reset)
(bind ?*GOAL-SELECTOR* random)
(run)
(do-for-all-facts ((?f domain-fact)) (eq ?f:name on)
  (printout t "  " ?f:name " " (implode$ ?f:param-values) crlf))
