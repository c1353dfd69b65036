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
;;; Which orders get a tree (production-strategy.clp): the highest complexity among the
;;; orders that are active, within their produce-ahead time, not too late to start,
;;; and within the limits of concurrent orders (per complexity 1/2/2/2, in total one per
;;; robot).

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
  (goal-class (class ENTER-FIELD) (param-names robot zone))
  (goal-class (class WAIT-NOTHING-EXECUTABLE))
  (goal-class (class BUFFER-CAP) (param-names target-mps cap-color))
  (goal-class (class DISCARD) (param-names wp-loc wp-side))
  (goal-class (class PAY-FOR-RINGS-WITH-BASE) (param-names wp-loc target-mps))
  (goal-class (class PAY-FOR-RINGS-WITH-CAP-CARRIER) (param-names wp-loc target-mps))
  (goal-class (class PAY-FOR-RINGS-WITH-CARRIER-FROM-SHELF) (param-names wp-loc target-mps))
  (goal-class (class MOUNT-RING) (param-names order ring-nr ring-color wp-loc target-mps))
  (goal-class (class MOUNT-CAP) (param-names order wp-loc target-mps))
  (goal-class (class DELIVER) (param-names order wp-loc target-mps))
  (goal-class (class PRODUCE-ORDER))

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
  (if ?best then (retract ?best)))

(deffunction rcll-drop-requests (?order ?step)
  "The requests of a step that is done (?step 0: every request of the order)."
  (do-for-all-facts ((?r rcll-request))
    (and (eq ?r:order ?order) (or (= ?step 0) (= ?r:step ?step)))
    (retract ?r)))

;;; The permanent goals.

(deffunction rcll-goal-id (?class)
  (bind ?*RCLL-GOAL-SEQ* (+ ?*RCLL-GOAL-SEQ* 1))
  (sym-cat ?class - ?*RCLL-GOAL-SEQ*))

(defrule rcll-formulate-support-goal
  (rcll-game (state PRODUCTION))
  (rcll-support-spec (class ?c) (params $?p))
  (not (goal (class ?c) (params $?p)))
  =>
  (assert (goal (id (rcll-goal-id ?c)) (class ?c) (mode FORMULATED) (params ?p)
                (priority (rcll-support-priority ?c ?p)))))

(defrule rcll-formulate-enter-field
  (rcll-game (state PRODUCTION))
  (rcll-robot (name ?r) (entered FALSE))
  (not (goal (class ENTER-FIELD) (params robot ?r $?)))
  =>
  (bind ?n (string-to-field (sub-string 6 6 ?r)))
  (assert (goal (id (sym-cat ENTER-FIELD- ?r)) (class ENTER-FIELD) (mode FORMULATED)
                (priority 2000) (params robot ?r zone (nth$ ?n (create$ C-Z33 C-Z23 C-Z43))))))

;;; The production strategy: which orders get a production tree.


(deffunction rcll-latest-start (?c)
  (switch ?c (case C0 then 1020) (case C1 then 960) (case C2 then 960) (default 900)))

(deffunction rcll-max-concurrent (?c)
  (if (eq ?c C0) then 1 else 2))

(deffunction rcll-producing (?c)
  "How many orders (of complexity ?c, or all for nil) have a production tree now."
  (bind ?n 0)
  (do-for-all-facts ((?g goal)) (eq ?g:class PRODUCE-ORDER)
    (if (or (eq ?c nil) (eq (goal-param ?g:meta complexity) ?c)) then (bind ?n (+ ?n 1))))
  ?n)

(deffunction rcll-strategy-pick ()
  (bind ?now (clock-now))
  (if (>= (rcll-producing nil) (max 1 (min 3 ?*RCLL-ROBOTS*))) then (return FALSE))
  (bind ?best FALSE)
  (bind ?best-rank 0)
  (do-for-all-facts ((?o rcll-order))
    (and (eq ?o:active TRUE) (eq ?o:started FALSE)
         (>= ?now (- ?o:start (rcll-ahead-time ?o:complexity)))
         (<= ?now (- ?o:end 60))
         (<= ?now (rcll-latest-start ?o:complexity))
         (< (rcll-producing ?o:complexity) (rcll-max-concurrent ?o:complexity)))
    ; highest complexity first, then the earliest end of the window
    (bind ?rank (- (* 10000 (rcll-order-priority ?o:complexity)) ?o:end))
    (if (or (not ?best) (> ?rank ?best-rank)) then
      (bind ?best ?o:id)
      (bind ?best-rank ?rank)))
  ?best)

(deffunction rcll-start-order (?id)
  "Formulates the production tree of order ?id and its support requests."
  (do-for-fact ((?o rcll-order)) (eq ?o:id ?id)
    (bind ?c ?o:complexity)
    (bind ?route (rcll-route ?o:rings ?o:cap))
    (bind ?n (length$ ?o:rings))
    (bind ?root (sym-cat PRODUCE-ORDER- ?id))
    (bind ?w (sym-cat WP- ?id))
    (bind ?from C-BS)
    (loop-for-count (?k 1 ?n)
      (bind ?color (nth$ ?k ?o:rings))
      (bind ?rs (nth$ ?k ?route))
      (bind ?prio (rcll-step-priority ?c ?k FALSE))
      (bind ?gid (sym-cat MOUNT-RING- ?id - ?k))
      (assert (goal (id ?gid) (class MOUNT-RING) (mode FORMULATED) (priority ?prio) (parent ?root)
                    (params order ?id ring-nr ?k ring-color ?color wp-loc ?from target-mps ?rs
                            then (nth$ (+ ?k 1) ?route) wp ?w)))
      (loop-for-count (?i 1 (rcll-ring-cost-of ?color))
        (rcll-request PAY ?rs ?id ?k (rcll-order-priority ?c)))
      (bind ?from ?rs))
    (bind ?cs (nth$ (+ ?n 1) ?route))
    (assert (goal (id (sym-cat MOUNT-CAP- ?id)) (class MOUNT-CAP) (mode FORMULATED) (parent ?root)
                  (priority (rcll-step-priority ?c (+ ?n 1) FALSE))
                  (params order ?id wp-loc ?from target-mps ?cs cap-color ?o:cap wp ?w)))
    (rcll-request BUFFER ?cs ?id (+ ?n 1) (rcll-order-priority ?c))
    (rcll-request DISCARD ?cs ?id (+ ?n 1) (rcll-order-priority ?c))
    (assert (goal (id (sym-cat DELIVER- ?id)) (class DELIVER) (mode FORMULATED) (parent ?root)
                  (priority (rcll-step-priority ?c (+ ?n 2) TRUE))
                  (params order ?id wp-loc ?cs target-mps C-DS wp ?w)))
    (assert (goal (id ?root) (class PRODUCE-ORDER) (sub-type CENTRAL-RUN-ALL-OF-SUBGOALS)
                  (mode FORMULATED) (priority (rcll-order-priority ?c))
                  (params order ?id) (meta complexity ?c)))
    (modify ?o (started TRUE))
    (rcll-log "start " ?id " " ?c " (window " ?o:start "-" ?o:end ")"))
  (rcll-update-priorities))

(defrule rcll-strategy-trigger
  "Whenever an order may become startable: its produce-ahead time (and its activation,
   game.clp, and a tree that finished, below)."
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
  (bind ?o (rcll-strategy-pick))
  (while ?o
    (rcll-start-order ?o)
    (bind ?o (rcll-strategy-pick))))

(defrule rcll-order-tree-done
  (declare (salience ?*RCLL-SAL-FINISHED*))
  (goal (class PRODUCE-ORDER) (mode FINISHED) (outcome ?out) (params order ?o))
  =>
  (rcll-drop-requests ?o 0)
  (rcll-update-priorities)
  (assert (rcll-strategy-check)))

(defrule rcll-deliver-ahead
  "DELIVER becomes possible ?*RCLL-DELIVER-AHEAD* s before the window opens."
  (declare (salience 50))
  ?f <- (rcll-timer-fired (kind deliver-ahead) (what ?o))
  =>
  (retract ?f)
  (assert (rcll-window-open ?o)))
