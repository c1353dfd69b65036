; (halt) in the actions of a watched rule: CLIPS warns that the actions were halted.
(defrule a => (halt) (printout t "x" crlf))
(defrule b => )
(watch rules)
(run)
(unwatch rules)
(reset)
(run)
(printout t "--" crlf)
