;;; clock.clp: event-driven time. Part of (require goal-reasoning).
;;;
;;; Whatever waits for a time asserts a clock-event. In VIRTUAL mode (the default) the clock
;;; jumps to the earliest future event once no other rule can fire, so an episode of
;;; simulated actions runs in no wall time; in WALL mode it follows (time) instead.

(defglobal
  ?*SALIENCE-CLOCK* = -10000
  ; VIRTUAL or WALL; a domain sets it (before reset) to run the same rules in real time.
  ?*CLOCK-MODE* = VIRTUAL)

(deffacts clock (clock (mode ?*CLOCK-MODE*)))

(deffunction clock-now ()
  (bind ?now 0.0)
  (do-for-fact ((?c clock)) TRUE (bind ?now ?c:now))
  ?now)

(deffunction clock-at (?time ?reason)
  "Wakes the engine at ?time (a clock-event)."
  (assert (clock-event (time ?time) (reason ?reason))))

(defrule clock-drop-past-events
  (declare (salience 10000))
  (clock (now ?now))
  ?e <- (clock-event (time ?t&:(<= ?t ?now)))
  =>
  (retract ?e))

(defrule clock-advance-virtual
  "Jumps to the earliest pending event. The minimum is found in the actions, one pass over
   the events, so the cost stays linear in the number of pending events."
  (declare (salience ?*SALIENCE-CLOCK*))
  ?c <- (clock (now ?now) (mode VIRTUAL))
  (exists (clock-event (time ?t&:(> ?t ?now))))
  =>
  (bind ?next FALSE)
  (do-for-all-facts ((?e clock-event)) (> ?e:time ?now)
    (if (or (not ?next) (< ?e:time ?next)) then (bind ?next ?e:time)))
  (modify ?c (now ?next)))

(defrule clock-start-wall
  (declare (salience 10000))
  ?c <- (clock (mode WALL) (started 0.0))
  =>
  (modify ?c (started (time)) (now 0.0)))

(defrule clock-advance-wall
  "Polls the wall clock while something is waiting for a time."
  (declare (salience ?*SALIENCE-CLOCK*))
  ?c <- (clock (now ?now) (mode WALL) (started ?s&~0.0))
  (exists (clock-event (time ?t&:(> ?t ?now))))
  =>
  (modify ?c (now (- (time) ?s))))
