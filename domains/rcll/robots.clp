;;; robots.clp: the robots and their skills, as the skill simulator runs them, on the
;;; library's plan executor and virtual clock. Part of domains/rcll.clp.
;;;
;;; Every plan action of the agent is a simulated skill (the library's default executor):
;;; when it becomes PENDING, rcll-skill-ready sets its duration from the situation (travel
;;; distance, how long a station still processes, a downtime, the delivery window) and
;;; makes it executable; when it succeeds, a rcll-effect-* rule changes the world.
;;; param-values of every action: the robot first, then the action's arguments.
;;;   move R M SIDE         drive to the INPUT or OUTPUT approach point of station M
;;;   enter-field R X Y     leave the insertion area for (X, Y)
;;;   get-base R BS W       the BS dispenses a base, the robot picks it up
;;;   wp-get R M W          wait for W at M's output, pick it up
;;;   wp-put R M W OP       put W on M's input (M prepared for OP)
;;;   get-shelf R CS W      take a cap carrier from the CS shelf
;;;   put-slide R RS W      feed W into the RS slide
;;;   discard R W           drop W
;;;   wait R SECONDS
;;;   wait-window R ORDER   wait until the order's delivery window opens
;;; Durations: the Carologistics 2019 skill averages; travel 2 s + 1.3 x distance at
;;; 0.5 m/s; both vary by +-?*RCLL-SKILL-NOISE* and are divided by ?*RCLL-ROBOT-SPEED*.

(defglobal
  ?*RCLL-T-WP-GET* = 20.94
  ?*RCLL-T-WP-PUT* = 19.24
  ?*RCLL-T-GET-SHELF* = 24.19
  ?*RCLL-T-PUT-SLIDE* = 23.49
  ?*RCLL-T-DISCARD* = 8.25
  ?*RCLL-T-ENTER-FIELD* = 12.68
  ?*RCLL-T-WAIT* = 30.0          ; WAIT-NOTHING-EXECUTABLE: at most this long (the CX: 6 s); any goal that needs the robot ends it
  ?*RCLL-START-X* = 6.0
  ?*RCLL-START-Y* = 0.5)

(deftemplate rcll-robot
  (slot name (type SYMBOL))
  ; WAITING: in WAIT-NOTHING-EXECUTABLE, which any other goal interrupts
  (slot state (type SYMBOL) (allowed-values IDLE BUSY WAITING) (default IDLE))
  (slot entered (type SYMBOL) (default FALSE))
  (slot goal (type SYMBOL) (default nil)))

(deftemplate rcll-robot-pos
  "Where a robot is (apart from rcll-robot, whose changes the agent's rules watch)."
  (slot robot (type SYMBOL))
  (slot x (type NUMBER))
  (slot y (type NUMBER)))

(defrule rcll-robots
  (declare (salience ?*RCLL-SAL-GAME*))
  (rcll-game (state PRODUCTION))
  (not (rcll-robot))
  =>
  (loop-for-count (?i 1 (max 1 (min 3 ?*RCLL-ROBOTS*)))
    (assert (rcll-robot (name (sym-cat robot ?i))))
    (assert (rcll-robot-pos (robot (sym-cat robot ?i)) (x ?*RCLL-START-X*) (y ?*RCLL-START-Y*)))))

;;; Durations.

(deffunction rcll-noisy (?seconds)
  "A skill's duration for this robot: noise, then the speed factor."
  (bind ?f (if (> ?*RCLL-SKILL-NOISE* 0)
            then (rcll-uniform (- 1 ?*RCLL-SKILL-NOISE*) (+ 1 ?*RCLL-SKILL-NOISE*))
            else 1.0))
  (/ (* ?seconds ?f) ?*RCLL-ROBOT-SPEED*))

(deffunction rcll-travel-time (?x1 ?y1 ?x2 ?y2)
  (bind ?d (sqrt (+ (* (- ?x2 ?x1) (- ?x2 ?x1)) (* (- ?y2 ?y1) (- ?y2 ?y1)))))
  (+ 2.0 (/ (* 1.3 ?d) 0.5)))

(deffunction rcll-point (?m ?side)
  "The approach point (x y) of station ?m's INPUT or OUTPUT."
  (bind ?p (create$ 0 0))
  (do-for-fact ((?s rcll-machine)) (eq ?s:name ?m)
    (bind ?p (if (eq ?side INPUT) then (create$ ?s:in-x ?s:in-y) else (create$ ?s:out-x ?s:out-y))))
  ?p)

(deffunction rcll-robot-travel (?r ?m ?side)
  (bind ?to (rcll-point ?m ?side))
  (bind ?t 0)
  (do-for-fact ((?b rcll-robot-pos)) (eq ?b:robot ?r)
    (bind ?t (rcll-travel-time ?b:x ?b:y (nth$ 1 ?to) (nth$ 2 ?to))))
  ?t)

(deffunction rcll-station-ready-in (?m ?w)
  "Seconds until workpiece ?w is at ?m's output (0 when it is)."
  (bind ?t 0)
  (do-for-fact ((?s rcll-machine)) (eq ?s:name ?m)
    (if (and (eq ?s:state PROCESSING) (eq ?s:wp ?w)) then
      (bind ?t (max 0 (- ?s:busy-until (clock-now))))))
  ?t)

(deffunction rcll-station-free-in (?m)
  "Seconds until ?m accepts a workpiece: the rest of WAIT-IDLE or of a downtime."
  (bind ?now (clock-now))
  (bind ?t 0)
  (do-for-fact ((?s rcll-machine)) (eq ?s:name ?m)
    (if (or (eq ?s:state WAIT-IDLE) (eq ?s:state BROKEN)) then
      (bind ?t (max 0 (- ?s:busy-until ?now)))))
  (max ?t (- (rcll-down-until ?m (+ ?now ?t)) ?now)))

(deffunction rcll-skill-duration (?name ?args)
  (bind ?r (nth$ 1 ?args))
  (switch ?name
    (case move then (rcll-noisy (rcll-robot-travel ?r (nth$ 2 ?args) (nth$ 3 ?args))))
    (case enter-field then
      (bind ?t (rcll-travel-time ?*RCLL-START-X* ?*RCLL-START-Y* (nth$ 2 ?args) (nth$ 3 ?args)))
      (rcll-noisy (+ ?*RCLL-T-ENTER-FIELD* ?t)))
    (case get-base then (+ ?*RCLL-T-BS* (rcll-noisy ?*RCLL-T-WP-GET*)))
    (case wp-get then
      (+ (rcll-station-ready-in (nth$ 2 ?args) (nth$ 3 ?args)) (rcll-noisy ?*RCLL-T-WP-GET*)))
    (case wp-put then (+ (rcll-station-free-in (nth$ 2 ?args)) (rcll-noisy ?*RCLL-T-WP-PUT*)))
    (case get-shelf then (rcll-noisy ?*RCLL-T-GET-SHELF*))
    (case put-slide then (rcll-noisy ?*RCLL-T-PUT-SLIDE*))
    (case discard then (rcll-noisy ?*RCLL-T-DISCARD*))
    (case wait then (nth$ 2 ?args))
    (case wait-window then
      (bind ?start 0)
      (do-for-fact ((?o rcll-order)) (eq ?o:id (nth$ 2 ?args)) (bind ?start ?o:start))
      (max 0 (- ?start (clock-now))))
    (default 1.0)))

(defrule rcll-skill-ready
  "A PENDING action of the agent gets its duration now and starts."
  (declare (salience ?*RCLL-SAL-EFFECT*))
  ?a <- (plan-action (state PENDING) (executable FALSE) (precondition rcll)
                     (action-name ?name) (param-values $?args))
  =>
  (modify ?a (executable TRUE) (duration (rcll-skill-duration ?name ?args))))

;;; Effects, when a skill succeeded (before the library makes the action FINAL).

(deffunction rcll-robot-at (?r ?x ?y)
  (do-for-fact ((?b rcll-robot-pos)) (eq ?b:robot ?r) (modify ?b (x ?x) (y ?y))))

(deffunction rcll-release (?m ?side)
  (do-for-all-facts ((?l rcll-reserved)) (and (eq ?l:machine ?m) (eq ?l:side ?side))
    (retract ?l)))

(defrule rcll-effect-move
  (declare (salience ?*RCLL-SAL-EFFECT*))
  (plan-action (state EXECUTION-SUCCEEDED) (action-name move) (param-values ?r ?m ?side))
  =>
  (bind ?p (rcll-point ?m ?side))
  (rcll-robot-at ?r (nth$ 1 ?p) (nth$ 2 ?p)))

(defrule rcll-effect-enter-field
  (declare (salience ?*RCLL-SAL-EFFECT*))
  (plan-action (state EXECUTION-SUCCEEDED) (action-name enter-field) (param-values ?r ?x ?y))
  =>
  (rcll-robot-at ?r ?x ?y)
  (do-for-fact ((?b rcll-robot)) (eq ?b:name ?r) (modify ?b (entered TRUE)))
  (rcll-log ?r " entered the field"))

(defrule rcll-effect-get-base
  (declare (salience ?*RCLL-SAL-EFFECT*))
  (plan-action (state EXECUTION-SUCCEEDED) (action-name get-base) (param-values ?r ?bs ?w))
  =>
  (rcll-release ?bs OUTPUT))

(defrule rcll-effect-wp-get
  (declare (salience ?*RCLL-SAL-EFFECT*))
  (plan-action (state EXECUTION-SUCCEEDED) (action-name wp-get) (param-values ?r ?m ?w))
  =>
  (rcll-station-taken ?m)
  (rcll-release ?m OUTPUT))

(defrule rcll-effect-wp-put
  (declare (salience ?*RCLL-SAL-EFFECT*))
  (plan-action (state EXECUTION-SUCCEEDED) (action-name wp-put) (param-values ?r ?m ?w ?op))
  =>
  (rcll-station-start ?m ?w ?op)
  (rcll-release ?m INPUT))

(defrule rcll-effect-get-shelf
  (declare (salience ?*RCLL-SAL-EFFECT*))
  (plan-action (state EXECUTION-SUCCEEDED) (action-name get-shelf) (param-values ?r ?cs ?w))
  =>
  (do-for-fact ((?s rcll-machine)) (eq ?s:name ?cs)
    ; a human refills the shelf, all three spots, once it is empty
    (assert (rcll-wp (id ?w) (base CLEAR) (cap ?s:cap-color) (site ?cs)))
    (modify ?s (shelf (if (<= ?s:shelf 1) then 3 else (- ?s:shelf 1))))))

(defrule rcll-effect-put-slide
  (declare (salience ?*RCLL-SAL-EFFECT*))
  (plan-action (state EXECUTION-SUCCEEDED) (action-name put-slide) (param-values ?r ?rs ?w))
  =>
  (do-for-fact ((?s rcll-machine)) (eq ?s:name ?rs)
    (modify ?s (slide-pending (max 0 (- ?s:slide-pending 1)))))
  (do-for-fact ((?f rcll-wp)) (eq ?f:id ?w) (retract ?f))
  (rcll-station-slide ?rs))

(defrule rcll-effect-discard
  (declare (salience ?*RCLL-SAL-EFFECT*))
  (plan-action (state EXECUTION-SUCCEEDED) (action-name discard) (param-values ?r ?w))
  =>
  (do-for-fact ((?f rcll-wp)) (eq ?f:id ?w) (retract ?f)))
