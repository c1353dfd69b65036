; A modify or duplicate in a rule's actions, on the fact-address variable of a deftemplate
; pattern, is checked against the deftemplate's slots once the rule is read ([TMPLTDEF1]),
; unless the actions rebind the variable.
(deftemplate robot (slot name) (slot battery))
(defrule charge ?r <- (robot (battery low)) => (modify ?r (batery full)))
(defrule clone ?r <- (robot) => (printout t "cloning" crlf) (duplicate ?r (nam copy)))
(defrule nested ?r <- (robot) => (if TRUE then (modify ?r (battery ok) (colour red))))
(defrule rebound ?r <- (robot) => (bind ?r 1) (modify ?r (whatever 1)))
(defrule ordered ?r <- (sensor 1) => (modify ?r (anything 2)))
(defrule fine ?r <- (robot) => (modify ?r (battery full)))
(list-defrules)
