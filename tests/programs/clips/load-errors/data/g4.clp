(printout t "x"
