;;; scoring-2023.clp: an option file for domains/rcll.clp: the 2023 scoring table
;;; (delivery 20/30/50/100 by complexity, quarter-window late deductions, no pre-cap points).
;;;   clipsx run domains/rcll.clp domains/rcll/scoring-2023.clp --seed 1
(defglobal ?*RCLL-SCORING* = 2023)
