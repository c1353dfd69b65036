;;; rl.clp: RCLL's spaces for RL goal selection (stdlib/clp/rl.clp) and the world facts
;;; its observation reads. Part of domains/rcll.clp.
;;;
;;;   clipsx spaces domains/rcll.clp
;;;   clipsx run domains/rcll.clp --selector rl --policy policies/rcll --seed 1
;;;
;;; Objects: a fixed universe, present from the reset on (the spaces are built then): the
;;; ten orders O1-O10, the seven stations, robots 1-3, complexities, station states and
;;; cap colours. So every grounding of every predicate is a feature, with all its
;;; parameters (the original work's observation grounded only the first parameter of each
;;; predicate and so never matched a fact of two parameters, and it saw only the objects
;;; that existed when its environment was built: rcll-cx.md section 4.3).
;;; Observation: the domain-facts below, derived under logical support from the game's
;;; facts (so they follow every change), and numeric features: the game time, per order its
;;; delivery window and production step, and the RS slides.
;;; Actions: one per goal class and the parameter that tells its goals apart: the order for
;;; the production steps (MOUNT-RING#order#O3: only the next step of an order can be
;;; executable, so the order names it; the original's MOUNT-RING#ring-color#..#wp-loc#..
;;; could not tell two orders apart), the station for the support goals.
;;; Rewards: every point the game awards (game.clp, rcll-award); the game's end ends the
;;; episode. With --selector rl an order's production tree is dispatched as soon as it is
;;; formulated, so every RL decision is a robot's goal (which order to start is choosing its
;;; first step), as in the original work's RL mode.

(deffacts rcll-rl-objects
  (domain-object-type (name order))
  (domain-object-type (name mps))
  (domain-object-type (name bs) (super-type mps))
  (domain-object-type (name cs) (super-type mps))
  (domain-object-type (name rs) (super-type mps))
  (domain-object-type (name ds) (super-type mps))
  (domain-object-type (name ss) (super-type mps))
  (domain-object-type (name robot))
  (domain-object-type (name complexity))
  (domain-object-type (name mps-state))
  (domain-object-type (name cap-color))
  (domain-object-type (name ring-color))
  (domain-object-type (name ring-nr))
  (domain-object-type (name mps-side))
  (domain-object-type (name zone))
  (domain-object (name O1) (type order)) (domain-object (name O2) (type order))
  (domain-object (name O3) (type order)) (domain-object (name O4) (type order))
  (domain-object (name O5) (type order)) (domain-object (name O6) (type order))
  (domain-object (name O7) (type order)) (domain-object (name O8) (type order))
  (domain-object (name O9) (type order)) (domain-object (name O10) (type order))
  (domain-object (name C-BS) (type bs)) (domain-object (name C-CS1) (type cs))
  (domain-object (name C-CS2) (type cs)) (domain-object (name C-RS1) (type rs))
  (domain-object (name C-RS2) (type rs)) (domain-object (name C-DS) (type ds))
  (domain-object (name C-SS) (type ss))
  (domain-object (name robot1) (type robot)) (domain-object (name robot2) (type robot))
  (domain-object (name robot3) (type robot))
  (domain-object (name C0) (type complexity)) (domain-object (name C1) (type complexity))
  (domain-object (name C2) (type complexity)) (domain-object (name C3) (type complexity))
  (domain-object (name IDLE) (type mps-state))
  (domain-object (name PROCESSING) (type mps-state))
  (domain-object (name READY-AT-OUTPUT) (type mps-state))
  (domain-object (name WAIT-IDLE) (type mps-state))
  (domain-object (name BROKEN) (type mps-state))
  (domain-object (name BLACK) (type cap-color)) (domain-object (name GREY) (type cap-color))
  (domain-object (name BLUE) (type ring-color)) (domain-object (name GREEN) (type ring-color))
  (domain-object (name ORANGE) (type ring-color))
  (domain-object (name YELLOW) (type ring-color))

  (domain-predicate (name order-complexity) (param-names o c) (param-types order complexity))
  (domain-predicate (name order-cap) (param-names o c) (param-types order cap-color))
  (domain-predicate (name order-competitive) (param-names o) (param-types order))
  (domain-predicate (name order-open) (param-names o) (param-types order))
  (domain-predicate (name order-started) (param-names o) (param-types order))
  (domain-predicate (name order-deliverable) (param-names o) (param-types order))
  (domain-predicate (name order-delivered) (param-names o) (param-types order))
  (domain-predicate (name mps-state) (param-names m s) (param-types mps mps-state))
  (domain-predicate (name mps-down) (param-names m) (param-types mps))
  (domain-predicate (name mps-holds-wp) (param-names m) (param-types mps))
  (domain-predicate (name cs-buffered) (param-names m) (param-types cs))
  (domain-predicate (name ring-costs) (param-names r) (param-types ring-color))
  (domain-predicate (name robot-entered) (param-names r) (param-types robot))
  (domain-predicate (name robot-free) (param-names r) (param-types robot))

  (rl-numeric-feature (name time) (template clock) (slot now) (min 0.0) (max 1200.0))
  (rl-numeric-feature (name slide-C-RS1) (template rcll-machine) (slot slide)
                      (key-slot name) (key C-RS1) (max 3))
  (rl-numeric-feature (name slide-C-RS2) (template rcll-machine) (slot slide)
                      (key-slot name) (key C-RS2) (max 3))
  ; per order: its delivery window and its production step (rings, then the cap)
  (rl-numeric-feature (name start-O1) (template rcll-order) (slot start) (key-slot id) (key O1) (max 1200))
  (rl-numeric-feature (name end-O1) (template rcll-order) (slot end) (key-slot id) (key O1) (max 1200))
  (rl-numeric-feature (name step-O1) (template rcll-order) (slot step) (key-slot id) (key O1) (max 4))
  (rl-numeric-feature (name start-O2) (template rcll-order) (slot start) (key-slot id) (key O2) (max 1200))
  (rl-numeric-feature (name end-O2) (template rcll-order) (slot end) (key-slot id) (key O2) (max 1200))
  (rl-numeric-feature (name step-O2) (template rcll-order) (slot step) (key-slot id) (key O2) (max 4))
  (rl-numeric-feature (name start-O3) (template rcll-order) (slot start) (key-slot id) (key O3) (max 1200))
  (rl-numeric-feature (name end-O3) (template rcll-order) (slot end) (key-slot id) (key O3) (max 1200))
  (rl-numeric-feature (name step-O3) (template rcll-order) (slot step) (key-slot id) (key O3) (max 4))
  (rl-numeric-feature (name start-O4) (template rcll-order) (slot start) (key-slot id) (key O4) (max 1200))
  (rl-numeric-feature (name end-O4) (template rcll-order) (slot end) (key-slot id) (key O4) (max 1200))
  (rl-numeric-feature (name step-O4) (template rcll-order) (slot step) (key-slot id) (key O4) (max 4))
  (rl-numeric-feature (name start-O5) (template rcll-order) (slot start) (key-slot id) (key O5) (max 1200))
  (rl-numeric-feature (name end-O5) (template rcll-order) (slot end) (key-slot id) (key O5) (max 1200))
  (rl-numeric-feature (name step-O5) (template rcll-order) (slot step) (key-slot id) (key O5) (max 4))
  (rl-numeric-feature (name start-O6) (template rcll-order) (slot start) (key-slot id) (key O6) (max 1200))
  (rl-numeric-feature (name end-O6) (template rcll-order) (slot end) (key-slot id) (key O6) (max 1200))
  (rl-numeric-feature (name step-O6) (template rcll-order) (slot step) (key-slot id) (key O6) (max 4))
  (rl-numeric-feature (name start-O7) (template rcll-order) (slot start) (key-slot id) (key O7) (max 1200))
  (rl-numeric-feature (name end-O7) (template rcll-order) (slot end) (key-slot id) (key O7) (max 1200))
  (rl-numeric-feature (name step-O7) (template rcll-order) (slot step) (key-slot id) (key O7) (max 4))
  (rl-numeric-feature (name start-O8) (template rcll-order) (slot start) (key-slot id) (key O8) (max 1200))
  (rl-numeric-feature (name end-O8) (template rcll-order) (slot end) (key-slot id) (key O8) (max 1200))
  (rl-numeric-feature (name step-O8) (template rcll-order) (slot step) (key-slot id) (key O8) (max 4))
  (rl-numeric-feature (name start-O9) (template rcll-order) (slot start) (key-slot id) (key O9) (max 1200))
  (rl-numeric-feature (name end-O9) (template rcll-order) (slot end) (key-slot id) (key O9) (max 1200))
  (rl-numeric-feature (name step-O9) (template rcll-order) (slot step) (key-slot id) (key O9) (max 4))
  (rl-numeric-feature (name start-O10) (template rcll-order) (slot start) (key-slot id) (key O10) (max 1200))
  (rl-numeric-feature (name end-O10) (template rcll-order) (slot end) (key-slot id) (key O10) (max 1200))
  (rl-numeric-feature (name step-O10) (template rcll-order) (slot step) (key-slot id) (key O10) (max 4))

  (rl-action-class (class ENTER-FIELD) (param-names))
  (rl-action-class (class WAIT-NOTHING-EXECUTABLE) (param-names))
  (rl-action-class (class BUFFER-CAP) (param-names target-mps))
  (rl-action-class (class DISCARD) (param-names wp-loc))
  (rl-action-class (class PAY-FOR-RINGS-WITH-BASE) (param-names target-mps))
  (rl-action-class (class PAY-FOR-RINGS-WITH-CAP-CARRIER) (param-names wp-loc target-mps))
  (rl-action-class (class PAY-FOR-RINGS-WITH-CARRIER-FROM-SHELF) (param-names wp-loc target-mps))
  (rl-action-class (class MOUNT-RING) (param-names order))
  (rl-action-class (class MOUNT-CAP) (param-names order))
  (rl-action-class (class DELIVER) (param-names order)))

;;; The observed world: domain-facts that hold while the game's facts say so. Only with
;;; --selector rl: in CLIPS every activation draws a number from the random stream, so
;;; rules that activated under every selector would change the seeded games (and the
;;; central and random agents' benchmark results); gated, they leave those untouched.

(defrule rcll-rl-order-static
  (declare (salience 10000))
  (logical (rcll-order (id ?o) (complexity ?c) (cap ?cap) (competitive ?comp)))
  (test (eq ?*GOAL-SELECTOR* rl))
  =>
  (assert (domain-fact (name order-complexity) (param-values ?o ?c)))
  (assert (domain-fact (name order-cap) (param-values ?o ?cap)))
  (if ?comp then (assert (domain-fact (name order-competitive) (param-values ?o)))))

(defrule rcll-rl-order-open
  (declare (salience 10000))
  (logical (rcll-order-open ?o))
  (test (eq ?*GOAL-SELECTOR* rl))
  =>
  (assert (domain-fact (name order-open) (param-values ?o))))

(defrule rcll-rl-order-started
  (declare (salience 10000))
  (logical (rcll-order (id ?o) (started TRUE) (delivered 0)))
  (test (eq ?*GOAL-SELECTOR* rl))
  =>
  (assert (domain-fact (name order-started) (param-values ?o))))

(defrule rcll-rl-order-deliverable
  (declare (salience 10000))
  (logical (rcll-window-open ?o))
  (test (eq ?*GOAL-SELECTOR* rl))
  =>
  (assert (domain-fact (name order-deliverable) (param-values ?o))))

(defrule rcll-rl-order-delivered
  (declare (salience 10000))
  (logical (rcll-order (id ?o) (delivered ?n&:(> ?n 0))))
  (test (eq ?*GOAL-SELECTOR* rl))
  =>
  (assert (domain-fact (name order-delivered) (param-values ?o))))

(defrule rcll-rl-mps
  (declare (salience 10000))
  (logical (rcll-machine (name ?m) (state ?s) (down ?down) (wp ?wp) (cap ?cap)))
  (test (eq ?*GOAL-SELECTOR* rl))
  =>
  (assert (domain-fact (name mps-state) (param-values ?m ?s)))
  (if ?down then (assert (domain-fact (name mps-down) (param-values ?m))))
  (if (neq ?wp nil) then (assert (domain-fact (name mps-holds-wp) (param-values ?m))))
  (if (neq ?cap nil) then (assert (domain-fact (name cs-buffered) (param-values ?m)))))

(defrule rcll-rl-ring-costs
  (declare (salience 10000))
  (logical (rcll-ring-cost (color ?c) (cost ?n&:(> ?n 0))))
  (test (eq ?*GOAL-SELECTOR* rl))
  =>
  (assert (domain-fact (name ring-costs) (param-values ?c))))

(defrule rcll-rl-robot
  (declare (salience 10000))
  (logical (rcll-robot (name ?r) (entered TRUE) (state ?s)))
  (test (eq ?*GOAL-SELECTOR* rl))
  =>
  (assert (domain-fact (name robot-entered) (param-values ?r)))
  (if (neq ?s BUSY) then (assert (domain-fact (name robot-free) (param-values ?r)))))

;;; With the RL selector an order's tree is dispatched at once: the selector chooses among
;;; the robots' goals only (the library offers a dispatched central tree's sub-goals).

(defrule rcll-rl-dispatch-order-tree
  (declare (salience (+ ?*SALIENCE-GOAL-SELECT* 1)))
  ?g <- (goal (class PRODUCE-ORDER) (mode FORMULATED) (parent nil))
  (test (eq ?*GOAL-SELECTOR* rl))       ; after a pattern: evaluated when a goal comes
  (not (goal (mode SELECTED|EXPANDED|COMMITTED)))
  =>
  (modify ?g (mode SELECTED)))

;;; Reward shaping (training sees it; the episode's total is the game's points): a
;;; production step's points (ring, pre-cap, cap) are paid when the step's goal completes,
;;; as the referee box does with workpiece tracking, instead of all at delivery; the
;;; delivery takes them back (the game awards them then), and so does the game's end for a
;;; product never delivered. So the score of an episode is the points, and the learner
;;; hears about a step when it is taken.

(deftemplate rcll-rl-credit
  "Points paid early for goal ?goal of ?order, to be taken back at its delivery."
  (slot goal (type SYMBOL))
  (slot order (type SYMBOL))
  (slot points (type INTEGER)))

(deffunction rcll-rl-step-points (?class ?o ?k)
  (bind ?p 0)
  (do-for-fact ((?f rcll-order)) (eq ?f:id ?o)
    (if (eq ?class MOUNT-CAP)
     then (bind ?p 10)
     else (bind ?p (rcll-ring-points (rcll-ring-cost-of (nth$ ?k ?f:rings))))
          (if (and (= ?k (length$ ?f:rings)) (<> ?*RCLL-SCORING* 2023)) then
            (bind ?p (+ ?p (rcll-precap-points ?f:complexity))))))
  ?p)

(defrule rcll-rl-credit-step
  (declare (salience 10000))
  (goal (id ?id) (class ?class&MOUNT-RING|MOUNT-CAP) (mode FINISHED) (outcome COMPLETED)
        (params $?params))
  (test (eq ?*GOAL-SELECTOR* rl))
  (not (rcll-rl-credited ?id))
  =>
  (assert (rcll-rl-credited ?id))
  (bind ?o (goal-param ?params order))
  (bind ?p (rcll-rl-step-points ?class ?o (if (eq ?class MOUNT-RING) then (goal-param ?params ring-nr) else 0)))
  (rl-reward ?p)
  (assert (rcll-rl-credit (goal ?id) (order ?o) (points ?p))))

(defrule rcll-rl-credit-delivered
  (declare (salience 10000))
  (rcll-delivered (order ?o))
  ?c <- (rcll-rl-credit (order ?o) (points ?p))
  (test (eq ?*GOAL-SELECTOR* rl))
  =>
  (retract ?c)
  (rl-reward (- 0 ?p)))

(defrule rcll-rl-credit-game-over
  (declare (salience (+ ?*RCLL-SAL-GAME* 1)))
  (rcll-game (state PRODUCTION))
  (clock (now ?now&:(>= ?now ?*RCLL-GAME-TIME*)))
  ?c <- (rcll-rl-credit (points ?p))
  (test (eq ?*GOAL-SELECTOR* rl))
  =>
  (retract ?c)
  (rl-reward (- 0 ?p)))
