;;; agent.clp: the Carologistics-style central agent (rcll-central, thesis era) on the
;;; goal-reasoning library. Part of domains/rcll.clp.
;;;
;;; Goals (all robot goals; the central agent's INSTRUCT-* goals are folded into the
;;; robots' puts, see stations.clp):
;;;   ENTER-FIELD (one robot at a time), WAIT-NOTHING-EXECUTABLE (6 s, only when nothing
;;;   else is executable), the permanent support goals BUFFER-CAP and DISCARD per CS,
;;;   PAY-FOR-RINGS-WITH-BASE per RS, PAY-FOR-RINGS-WITH-CAP-CARRIER and
;;;   PAY-FOR-RINGS-WITH-CARRIER-FROM-SHELF per (CS, RS), and per started order one
;;;   production tree PRODUCE-ORDER-<id>, a CENTRAL-RUN-ALL-OF-SUBGOALS goal over
;;;   MOUNT-RING (one per ring), MOUNT-CAP and DELIVER: its executable sub-goals are
;;;   offered to the selector like root goals.
;;; Executability: direct rules over the world facts (rcll-exec, under logical support), as
;;; goal-executability.clp does; the library's grounded domain model would re-ground ~30
;;; goals on every change of a station or robot and is not used here.
;;; Priorities (thesis era, static): an order's goals C0 30, C1 40, C2 50, C3 60, plus 100
;;; per production step done before, plus 1000 for DELIVER; support goals take the
;;; priority of the requests an order made when it started (pay per additional base,
;;; buffer and discard for its cap), else a small one. --selector central picks the
;;; highest; random a uniformly random executable goal.
;;; Which orders are produced (production-strategy.clp's filters): an order gets its tree
;;; while it is open (active, within its produce-ahead time, not too late to start); its
;;; first step is executable within the limits of concurrent orders (per complexity
;;; 1/2/2/2, in total one per robot, at most 3), so which open order starts is the
;;; selector's decision: central takes the highest complexity first.

(defglobal
  ?*RCLL-SAL-EXEC* = 4000
  ?*RCLL-SAL-EXEC-SYNC* = 3900
  ?*RCLL-SAL-FINISHED* = 100
  ?*RCLL-GOAL-SEQ* = 0
  ?*RCLL-WP-SEQ* = 0)

(deftemplate rcll-request
  "A support request of a started order: PAY (one per additional base of ring step),
   BUFFER and DISCARD (for its cap, step = the cap step)."
  (slot id (type INTEGER))
  (slot kind (type SYMBOL) (allowed-values PAY BUFFER DISCARD))
  (slot machine (type SYMBOL))
  (slot order (type SYMBOL))
  (slot step (type INTEGER))
  (slot prio (type NUMBER)))

(deftemplate rcll-support-spec
  (slot class (type SYMBOL))
  (multislot params))

(deffacts rcll-goal-classes
  ; the parameter types are rl.clp's object types (the RL action space enumerates them)
  (goal-class (class ENTER-FIELD) (param-names robot zone) (param-types robot zone))
  (goal-class (class WAIT-NOTHING-EXECUTABLE))
  (goal-class (class BUFFER-CAP) (param-names target-mps cap-color) (param-types cs cap-color))
  (goal-class (class DISCARD) (param-names wp-loc wp-side) (param-types cs mps-side))
  (goal-class (class PAY-FOR-RINGS-WITH-BASE) (param-names wp-loc target-mps)
              (param-types bs rs))
  (goal-class (class PAY-FOR-RINGS-WITH-CAP-CARRIER) (param-names wp-loc target-mps)
              (param-types cs rs))
  (goal-class (class PAY-FOR-RINGS-WITH-CARRIER-FROM-SHELF) (param-names wp-loc target-mps)
              (param-types cs rs))
  (goal-class (class MOUNT-RING) (param-names order ring-nr ring-color wp-loc target-mps)
              (param-types order ring-nr ring-color mps rs))
  (goal-class (class MOUNT-CAP) (param-names order wp-loc target-mps) (param-types order mps cs))
  (goal-class (class DELIVER) (param-names order wp-loc target-mps) (param-types order cs ds))
  (goal-class (class PRODUCE-ORDER) (param-names order) (param-types order))

  (rcll-support-spec (class WAIT-NOTHING-EXECUTABLE))
  (rcll-support-spec (class BUFFER-CAP) (params target-mps C-CS1 cap-color GREY))
  (rcll-support-spec (class BUFFER-CAP) (params target-mps C-CS2 cap-color BLACK))
  (rcll-support-spec (class DISCARD) (params wp-loc C-CS1 wp-side OUTPUT))
  (rcll-support-spec (class DISCARD) (params wp-loc C-CS2 wp-side OUTPUT))
  (rcll-support-spec (class PAY-FOR-RINGS-WITH-BASE) (params wp-loc C-BS target-mps C-RS1))
  (rcll-support-spec (class PAY-FOR-RINGS-WITH-BASE) (params wp-loc C-BS target-mps C-RS2))
  (rcll-support-spec (class PAY-FOR-RINGS-WITH-CAP-CARRIER) (params wp-loc C-CS1 target-mps C-RS1))
  (rcll-support-spec (class PAY-FOR-RINGS-WITH-CAP-CARRIER) (params wp-loc C-CS1 target-mps C-RS2))
  (rcll-support-spec (class PAY-FOR-RINGS-WITH-CAP-CARRIER) (params wp-loc C-CS2 target-mps C-RS1))
  (rcll-support-spec (class PAY-FOR-RINGS-WITH-CAP-CARRIER) (params wp-loc C-CS2 target-mps C-RS2))
  (rcll-support-spec (class PAY-FOR-RINGS-WITH-CARRIER-FROM-SHELF) (params wp-loc C-CS1 target-mps C-RS1))
  (rcll-support-spec (class PAY-FOR-RINGS-WITH-CARRIER-FROM-SHELF) (params wp-loc C-CS1 target-mps C-RS2))
  (rcll-support-spec (class PAY-FOR-RINGS-WITH-CARRIER-FROM-SHELF) (params wp-loc C-CS2 target-mps C-RS1))
  (rcll-support-spec (class PAY-FOR-RINGS-WITH-CARRIER-FROM-SHELF) (params wp-loc C-CS2 target-mps C-RS2)))

;;; Helpers: the product's route and the priorities.

(deffunction rcll-rs-of (?color)
  (if (member$ ?color (create$ ORANGE GREEN)) then C-RS1 else C-RS2))

(deffunction rcll-cs-of (?cap)
  (if (eq ?cap GREY) then C-CS1 else C-CS2))

(deffunction rcll-route (?rings ?cap)
  "The stations of an order's steps: one RS per ring, the CS, the DS."
  (bind ?out (create$))
  (foreach ?r ?rings (bind ?out (create$ ?out (rcll-rs-of ?r))))
  (create$ ?out (rcll-cs-of ?cap) C-DS))

(deffunction rcll-next-other (?route ?k)
  "The first station after step ?k of ?route that is not step ?k's: where the workpiece
   must go once it leaves that station (the agent's deadlock check, execution.clp)."
  (loop-for-count (?j (+ ?k 1) (length$ ?route))
    (if (neq (nth$ ?j ?route) (nth$ ?k ?route)) then (return (nth$ ?j ?route))))
  nil)

(deffunction rcll-order-priority (?complexity)
  (switch ?complexity (case C0 then 30) (case C1 then 40) (case C2 then 50) (default 60)))

(deffunction rcll-step-priority (?complexity ?step ?deliver)
  "Step ?step (1-based) of an order: +100 per step before it, +1000 to deliver."
  (+ (rcll-order-priority ?complexity) (* 100 (- ?step 1)) (if ?deliver then 1000 else 0)))

(deffunction rcll-request-prio (?kind ?machine)
  "The highest priority of the open requests of ?kind at ?machine, or FALSE."
  (bind ?best FALSE)
  (do-for-all-facts ((?r rcll-request)) (and (eq ?r:kind ?kind) (eq ?r:machine ?machine))
    (if (or (not ?best) (> ?r:prio ?best)) then (bind ?best ?r:prio)))
  ?best)

(deffunction rcll-or (?value ?default)
  (if ?value then ?value else ?default))

(deffunction rcll-support-priority (?class ?params)
  (bind ?m (goal-param ?params wp-loc))
  (bind ?t (goal-param ?params target-mps))
  (switch ?class
    (case BUFFER-CAP then (rcll-or (rcll-request-prio BUFFER ?t) 2))
    (case DISCARD then (rcll-or (rcll-request-prio DISCARD ?m) 5))
    (case PAY-FOR-RINGS-WITH-BASE then (rcll-or (rcll-request-prio PAY ?t) 1))
    (case PAY-FOR-RINGS-WITH-CAP-CARRIER then
      (+ 2 (max (rcll-or (rcll-request-prio PAY ?t) 0) (rcll-or (rcll-request-prio DISCARD ?m) 5))))
    (case PAY-FOR-RINGS-WITH-CARRIER-FROM-SHELF then
      (bind ?p (rcll-request-prio PAY ?t))
      (if ?p then (- ?p 1) else 0))
    (default 0)))

(deffunction rcll-update-priorities ()
  "Support goals follow the requests."
  (do-for-all-facts ((?g goal))
    (and (eq ?g:mode FORMULATED) (eq ?g:parent nil) (neq ?g:class ENTER-FIELD)
         (neq ?g:class PRODUCE-ORDER))
    (bind ?p (rcll-support-priority ?g:class ?g:params))
    (if (<> ?p ?g:priority) then (modify ?g (priority ?p)))))

(deffunction rcll-request (?kind ?machine ?order ?step ?prio)
  (bind ?*RCLL-GOAL-SEQ* (+ ?*RCLL-GOAL-SEQ* 1))
  (assert (rcll-request (id ?*RCLL-GOAL-SEQ*) (kind ?kind) (machine ?machine) (order ?order)
                        (step ?step) (prio ?prio))))

(deffunction rcll-fulfil (?kind ?machine)
  "A support goal served one request: the most urgent one of ?kind at ?machine."
  (bind ?best FALSE)
  (do-for-all-facts ((?r rcll-request)) (and (eq ?r:kind ?kind) (eq ?r:machine ?machine))
    (if (or (not ?best) (> ?r:prio (fact-slot-value ?best prio))) then (bind ?best ?r)))
  (if ?best then (retract ?best) TRUE else FALSE))

(deffunction rcll-drop-requests (?order ?step)
  "The requests of a step that is done (?step 0: every request of the order)."
  (bind ?dropped FALSE)
  (do-for-all-facts ((?r rcll-request))
    (and (eq ?r:order ?order) (or (= ?step 0) (= ?r:step ?step)))
    (retract ?r)
    (bind ?dropped TRUE))
  ?dropped)

;;; The permanent goals.

(deffunction rcll-goal-id (?class)
  (bind ?*RCLL-GOAL-SEQ* (+ ?*RCLL-GOAL-SEQ* 1))
  (sym-cat ?class - ?*RCLL-GOAL-SEQ*))

(deffunction rcll-formulate-support-goal (?c ?p)
  (assert (goal (id (rcll-goal-id ?c)) (class ?c) (mode FORMULATED) (params ?p)
                (priority (rcll-support-priority ?c ?p)))))

(defrule rcll-formulate-support-goals
  (rcll-game (state PRODUCTION))
  (rcll-support-spec (class ?c) (params $?p))
  =>
  (rcll-formulate-support-goal ?c ?p))

(defrule rcll-reformulate-support-goal
  "A support goal is formulated again as soon as it is done (RETRACTED, about to go)."
  (goal (class ?c) (mode RETRACTED) (parent nil) (params $?p))
  (rcll-support-spec (class ?c) (params $?p))
  =>
  (rcll-formulate-support-goal ?c ?p))

(defrule rcll-formulate-enter-field
  (rcll-game (state PRODUCTION))
  (rcll-robot (name ?r) (entered FALSE))
  (not (goal (class ENTER-FIELD) (params robot ?r $?)))
  =>
  (bind ?n (string-to-field (sub-string 6 6 ?r)))
  (assert (goal (id (sym-cat ENTER-FIELD- ?r)) (class ENTER-FIELD) (mode FORMULATED)
                (priority 2000) (params robot ?r zone (nth$ ?n (create$ C-Z33 C-Z23 C-Z43))))))

;;; The production strategy. An order gets its production tree once it is open: active,
;;; within its produce-ahead time, and neither later than 60 s before its window ends nor
;;; than the latest start of its complexity (then it closes, and an unstarted tree goes).
;;; Which open order is started is the selector's choice among the first steps, which are
;;; executable while fewer orders than robots (at most 3, and 1/2/2/2 per complexity C0-C3)
;;; are in production: the priority selector takes the highest complexity first.

(deftemplate rcll-production
  "How many orders are in production (their first step taken), in total and per
   complexity C0 C1 C2 C3."
  (slot total (type INTEGER) (default 0))
  (multislot counts (type INTEGER) (default 0 0 0 0)))

(deffacts rcll-production (rcll-production))

(deffunction rcll-latest-start (?c)
  (switch ?c (case C0 then 1020) (case C1 then 960) (case C2 then 960) (default 900)))

(deffunction rcll-max-concurrent (?c)
  (if (eq ?c C0) then 1 else 2))

(deffunction rcll-max-orders ()
  (max 1 (min 3 ?*RCLL-ROBOTS*)))

(deffunction rcll-complexity-index (?c)
  (switch ?c (case C0 then 1) (case C1 then 2) (case C2 then 3) (default 4)))

(deffunction rcll-may-start (?c ?total ?counts)
  "Whether one more order of complexity ?c may go into production."
  (and (< ?total (rcll-max-orders))
       (< (nth$ (rcll-complexity-index ?c) ?counts) (rcll-max-concurrent ?c))))

(deffunction rcll-count-production (?c ?delta)
  (do-for-fact ((?p rcll-production)) TRUE
    (bind ?i (rcll-complexity-index ?c))
    (modify ?p (total (+ ?p:total ?delta))
               (counts (replace$ ?p:counts ?i ?i (+ (nth$ ?i ?p:counts) ?delta))))))

(deffunction rcll-order-tree (?id)
  "Formulates the production tree of order ?id: MOUNT-RING per ring, MOUNT-CAP, DELIVER."
  (do-for-fact ((?o rcll-order)) (eq ?o:id ?id)
    (bind ?c ?o:complexity)
    (bind ?route (rcll-route ?o:rings ?o:cap))
    (bind ?n (length$ ?o:rings))
    (bind ?root (sym-cat PRODUCE-ORDER- ?id))
    (bind ?w (sym-cat WP- ?id))
    (bind ?from C-BS)
    (loop-for-count (?k 1 ?n)
      (bind ?rs (nth$ ?k ?route))
      (assert (goal (id (sym-cat MOUNT-RING- ?id - ?k)) (class MOUNT-RING) (mode FORMULATED)
                    (priority (rcll-step-priority ?c ?k FALSE)) (parent ?root)
                    (params order ?id ring-nr ?k ring-color (nth$ ?k ?o:rings) wp-loc ?from
                            target-mps ?rs then (rcll-next-other ?route ?k) wp ?w)))
      (bind ?from ?rs))
    (bind ?cs (nth$ (+ ?n 1) ?route))
    (assert (goal (id (sym-cat MOUNT-CAP- ?id)) (class MOUNT-CAP) (mode FORMULATED) (parent ?root)
                  (priority (rcll-step-priority ?c (+ ?n 1) FALSE))
                  (params order ?id wp-loc ?from target-mps ?cs cap-color ?o:cap wp ?w)))
    (assert (goal (id (sym-cat DELIVER- ?id)) (class DELIVER) (mode FORMULATED) (parent ?root)
                  (priority (rcll-step-priority ?c (+ ?n 2) TRUE))
                  (params order ?id wp-loc ?cs target-mps C-DS wp ?w)))
    (assert (goal (id ?root) (class PRODUCE-ORDER) (sub-type CENTRAL-RUN-ALL-OF-SUBGOALS)
                  (mode FORMULATED) (priority (rcll-order-priority ?c))
                  (params order ?id) (meta complexity ?c)))
    (assert (rcll-order-open ?id))
    (rcll-log "open " ?id " " ?c " (window " ?o:start "-" ?o:end ")")))

(deffunction rcll-open-orders ()
  "Formulates the trees of the orders that are open now."
  (bind ?now (clock-now))
  (do-for-all-facts ((?o rcll-order))
    (and (eq ?o:active TRUE) (eq ?o:started FALSE)
         (>= ?now (- ?o:start (rcll-ahead-time ?o:complexity)))
         (< ?now (min (- ?o:end 60) (rcll-latest-start ?o:complexity)))
         (not (any-factp ((?g goal)) (eq ?g:id (sym-cat PRODUCE-ORDER- ?o:id)))))
    (rcll-timer (min (- ?o:end 60) (rcll-latest-start ?o:complexity)) close ?o:id)
    (rcll-order-tree ?o:id)))

(deffunction rcll-order-started (?id)
  "The first step of order ?id is under way: it is in production, and asks for support
   (a PAY request per additional base of each ring, BUFFER and DISCARD for its cap)."
  (do-for-fact ((?o rcll-order)) (eq ?o:id ?id)
    (bind ?prio (rcll-order-priority ?o:complexity))
    (bind ?route (rcll-route ?o:rings ?o:cap))
    (loop-for-count (?k 1 (length$ ?o:rings))
      (loop-for-count (?i 1 (rcll-ring-cost-of (nth$ ?k ?o:rings)))
        (rcll-request PAY (nth$ ?k ?route) ?id ?k ?prio)))
    (bind ?cap-step (+ 1 (length$ ?o:rings)))
    (rcll-request BUFFER (nth$ ?cap-step ?route) ?id ?cap-step ?prio)
    (rcll-request DISCARD (nth$ ?cap-step ?route) ?id ?cap-step ?prio)
    (rcll-count-production ?o:complexity 1)
    (modify ?o (started TRUE))
    (rcll-log "start " ?id " " ?o:complexity))
  (rcll-update-priorities))

(defrule rcll-strategy-trigger
  "An order may open at its activation (game.clp) and its produce-ahead time."
  (declare (salience 50))
  ?f <- (rcll-timer-fired (kind ahead) (what ?o))
  =>
  (retract ?f)
  (assert (rcll-strategy-check)))

(defrule rcll-strategy
  (declare (salience 50))
  ?f <- (rcll-strategy-check)
  =>
  (retract ?f)
  (rcll-open-orders))

(defrule rcll-order-close
  "Too late to start: the order closes, and its tree goes unless it was started."
  (declare (salience 50))
  ?f <- (rcll-timer-fired (kind close) (what ?o))
  ?x <- (rcll-order-open ?o)
  =>
  (retract ?f ?x)
  (do-for-fact ((?r rcll-order)) (and (eq ?r:id ?o) (eq ?r:started FALSE))
    (rcll-log "close " ?o " unstarted")
    (goal-retract-tree (sym-cat PRODUCE-ORDER- ?o))))

(defrule rcll-order-tree-done
  (declare (salience ?*RCLL-SAL-FINISHED*))
  (goal (class PRODUCE-ORDER) (mode FINISHED) (outcome ?out) (params order ?o))
  (rcll-order (id ?o) (complexity ?c) (started ?started))
  =>
  (if ?started then (rcll-count-production ?c -1))
  (if (rcll-drop-requests ?o 0) then (rcll-update-priorities)))

(defrule rcll-deliver-ahead
  "DELIVER becomes possible ?*RCLL-DELIVER-AHEAD* s before the window opens."
  (declare (salience 50))
  ?f <- (rcll-timer-fired (kind deliver-ahead) (what ?o))
  =>
  (retract ?f)
  (assert (rcll-window-open ?o)))
