(printout t "x")
(foo bar)
