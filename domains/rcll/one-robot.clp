(defglobal ?*RCLL-ROBOTS* = 1 ?*RCLL-ROBOT-SPEED* = 3.0)
