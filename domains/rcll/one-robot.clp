;;; one-robot.clp: an option file for domains/rcll.clp: one robot at triple speed, the
;;; setting of the original RL work. Load it after the domain:
;;;   clipsx run domains/rcll.clp domains/rcll/one-robot.clp --seed 1
(defglobal ?*RCLL-ROBOTS* = 1 ?*RCLL-ROBOT-SPEED* = 3.0)
