;;; blocksworld.clp: towers of blocks, built by a one-handed robot against a time budget.
;;;
;;; Five blocks start on the table or in random stacks (seeded: clipsx run ... --seed N).
;;; Every tower that could be built is a goal: TowerC1 (upper lower) puts one block on
;;; another, TowerC2 (top middle bottom) builds a tower of three; each takes blocks that are
;;; clear and on the table, and is one action (stack-2, stack-3) of the domain model, whose
;;; precondition decides the goal's executability and whose effects change the world.
;;; A TowerC1 scores 2 in 2 s, a TowerC2 scores 6 in 5 s, and the episode ends after 8 s
;;; of (virtual) time or when no goal is executable: which goals are chosen, in which order,
;;; decides the score. Run with --selector priority (default), random, or rl with a trained
;;; policy (clipsx run domains/blocksworld.clp --selector rl --policy policies/blocksworld).
;;; For RL goal selection (stdlib/clp/rl.clp) the domain declares its action space (both
;;; tower classes, no block twice), a time feature beside the default predicate features,
;;; reports each tower's points with (rl-reward) and ends the episode with (rl-episode-end):
;;; clipsx spaces domains/blocksworld.clp prints the spaces.
;;; Written on the clipsx goal-reasoning library; no Rust.

(require goal-reasoning)

(defglobal
  ?*GOAL-SERIAL* = TRUE
  ?*BW-BLOCKS* = (create$ A B C D E)
  ?*BW-TIME-BUDGET* = 8.0)

(deftemplate bw-score (slot points (type INTEGER) (default 0)))

(deftemplate bw-episode-over (slot reason (type SYMBOL)))

;;; The domain model.

(deffacts bw-domain
  (domain-object-type (name block))
  (domain-predicate (name on) (param-names upper lower) (param-types block block))
  (domain-predicate (name ontable) (param-names b) (param-types block))
  (domain-predicate (name clear) (param-names b) (param-types block))

  (goal-class (class TowerC1) (param-names upper lower) (param-types block block))
  (goal-class (class TowerC2) (param-names top middle bottom) (param-types block block block))

  (domain-operator (name stack-2) (param-names upper lower))
  (domain-operator (name stack-3) (param-names top middle bottom))

  ; The blocks exist from the reset on (the spaces are built from them); where they start
  ; is drawn by bw-initial-state.
  (domain-object (name A) (type block))
  (domain-object (name B) (type block))
  (domain-object (name C) (type block))
  (domain-object (name D) (type block))
  (domain-object (name E) (type block))
  (bw-setup)

  ; The RL spaces: the default predicate features (on, ontable, clear over the blocks),
  ; the time spent, and one action per tower goal.
  (rl-numeric-feature (name time) (template clock) (slot now) (min 0.0) (max 8.0))
  (rl-action-class (class TowerC1) (distinct-values TRUE))
  (rl-action-class (class TowerC2) (distinct-values TRUE))

  (bw-score))

;;; Preconditions: the blocks are distinct, clear and on the table. Nearly the same formula
;;; decides whether the goal is executable (part-of the class) and whether the action is
;;; (part-of the operator), through two copies rooted at each; the goal's copy leaves out
;;; the distinctness tests, which bw-formulate-goals guarantees (a goal of two equal blocks
;;; is never made): an episode grounds 200 negations and their 200 equality atoms fewer for
;;; its 80 goals (about 1,100 rule firings instead of 1,900), and plays the same.

(deffunction bw-precondition (?root ?names ?distinct)
  "Asserts the precondition tree of ?root over the blocks named ?names; with ?distinct,
   also that no two of them are the same block."
  (bind ?top (sym-cat ?root -pre))
  (assert (pddl-formula (id ?top) (part-of ?root) (type conjunction)))
  (foreach ?n ?names
    (assert (pddl-predicate (id (sym-cat ?top -clear- ?n)) (part-of ?top) (predicate clear)
                            (param-names ?n)))
    (assert (pddl-predicate (id (sym-cat ?top -ontable- ?n)) (part-of ?top) (predicate ontable)
                            (param-names ?n))))
  (if (not ?distinct) then (return))
  (loop-for-count (?i 1 (length$ ?names))
    (loop-for-count (?j (+ ?i 1) (length$ ?names))
      (bind ?ni (nth$ ?i ?names))
      (bind ?nj (nth$ ?j ?names))
      (bind ?neg (sym-cat ?top -distinct- ?ni - ?nj))
      (assert (pddl-formula (id ?neg) (part-of ?top) (type negation)))
      (assert (pddl-predicate (id (sym-cat ?neg -eq)) (part-of ?neg) (predicate EQUALITY)
                              (param-names ?ni ?nj))))))

(deffunction bw-effect (?op ?type ?predicate $?names)
  (assert (domain-effect (name (sym-cat ?op - ?type - ?predicate - (implode$ ?names)))
                         (part-of ?op) (predicate ?predicate) (param-names ?names) (type ?type))))

(defrule bw-define-operators
  (declare (salience 9000))
  (domain-operator (name stack-2))
  (not (pddl-formula (part-of stack-2)))
  =>
  (bw-precondition TowerC1 (create$ upper lower) FALSE)
  (bw-precondition stack-2 (create$ upper lower) TRUE)
  (bw-precondition TowerC2 (create$ top middle bottom) FALSE)
  (bw-precondition stack-3 (create$ top middle bottom) TRUE)
  (bw-effect stack-2 POSITIVE on upper lower)
  (bw-effect stack-2 NEGATIVE ontable upper)
  (bw-effect stack-2 NEGATIVE clear lower)
  (bw-effect stack-3 POSITIVE on top middle)
  (bw-effect stack-3 POSITIVE on middle bottom)
  (bw-effect stack-3 NEGATIVE ontable top)
  (bw-effect stack-3 NEGATIVE ontable middle)
  (bw-effect stack-3 NEGATIVE clear middle)
  (bw-effect stack-3 NEGATIVE clear bottom))

;;; The initial state: the blocks in a seeded random order, each put on the table or, one
;;; time in three, on the block before it.

(deffunction bw-shuffle (?items)
  (bind ?out (create$))
  (while (> (length$ ?items) 0)
    (bind ?i (random 1 (length$ ?items)))
    (bind ?out (create$ ?out (nth$ ?i ?items)))
    (bind ?items (delete$ ?items ?i ?i)))
  ?out)

(defrule bw-initial-state
  (declare (salience 9000))
  ?setup <- (bw-setup)
  =>
  (retract ?setup)
  (bind ?below nil)
  (foreach ?b (bw-shuffle ?*BW-BLOCKS*)
    (if (and (neq ?below nil) (= (random 1 3) 1))
     then (assert (domain-fact (name on) (param-values ?b ?below)))
          (do-for-fact ((?f domain-fact))
            (and (eq ?f:name clear) (eq ?f:param-values (create$ ?below)))
            (retract ?f))
          (printout t "[bw] " ?b " starts on " ?below crlf)
     else (assert (domain-fact (name ontable) (param-values ?b)))
          (printout t "[bw] " ?b " starts on the table" crlf))
    (assert (domain-fact (name clear) (param-values ?b)))
    (bind ?below ?b))
  (clock-at ?*BW-TIME-BUDGET* end-of-episode))

;;; Goal formulation: one goal per class and ordering of distinct blocks.

(defrule bw-formulate-goals
  (declare (salience 8000))
  (domain-object (type block))
  (not (bw-setup))
  (not (goal))
  (not (bw-episode-over))
  =>
  (bind ?blocks (domain-objects-of-type block))
  (foreach ?u ?blocks
    (foreach ?l ?blocks
      (if (neq ?u ?l) then
        (assert (goal (id (sym-cat TOWER-C1- ?u - ?l)) (class TowerC1) (mode FORMULATED)
                      (priority 1.0) (params upper ?u lower ?l)))
        (foreach ?b ?blocks
          (if (and (neq ?b ?u) (neq ?b ?l)) then
            (assert (goal (id (sym-cat TOWER-C2- ?u - ?l - ?b)) (class TowerC2) (mode FORMULATED)
                          (priority 1.2) (params top ?u middle ?l bottom ?b)))))))))

;;; Expansion: one action per goal.

(defrule bw-expand-tower-c1
  ?g <- (goal (id ?id) (class TowerC1) (mode SELECTED) (params upper ?u lower ?l))
  =>
  (assert (plan (id (sym-cat ?id -PLAN)) (goal-id ?id)))
  (assert (plan-action (id 1) (goal-id ?id) (plan-id (sym-cat ?id -PLAN)) (action-name stack-2)
                       (param-names upper lower) (param-values ?u ?l) (duration 2.0)))
  (modify ?g (mode EXPANDED)))

(defrule bw-expand-tower-c2
  ?g <- (goal (id ?id) (class TowerC2) (mode SELECTED) (params top ?t middle ?m bottom ?b))
  =>
  (assert (plan (id (sym-cat ?id -PLAN)) (goal-id ?id)))
  (assert (plan-action (id 1) (goal-id ?id) (plan-id (sym-cat ?id -PLAN)) (action-name stack-3)
                       (param-names top middle bottom) (param-values ?t ?m ?b) (duration 5.0)))
  (modify ?g (mode EXPANDED)))

;;; Evaluation: completed towers score.

(defrule bw-evaluate-completed
  (goal (id ?id) (class ?class) (mode FINISHED) (outcome COMPLETED))
  (not (bw-scored ?id))
  ?s <- (bw-score (points ?p))
  =>
  (assert (bw-scored ?id))
  (bind ?points (if (eq ?class TowerC2) then 6 else 2))
  (rl-reward ?points)
  (modify ?s (points (+ ?p ?points))))

;;; The end of the episode.

(defrule bw-time-budget-spent
  (declare (salience 9500))
  (clock (now ?now&:(>= ?now ?*BW-TIME-BUDGET*)))
  (not (bw-episode-over))
  =>
  (assert (bw-episode-over (reason time-budget-spent))))

(defrule bw-nothing-executable
  (declare (salience -9999))
  (domain-object (type block))
  (not (goal (mode ~FORMULATED)))
  (not (goal (mode FORMULATED) (is-executable TRUE)))
  (not (bw-episode-over))
  =>
  (assert (bw-episode-over (reason no-executable-goal))))

(defrule bw-report
  (declare (salience 9400))
  (bw-episode-over (reason ?why))
  (bw-score (points ?p))
  =>
  (printout t "[bw] episode over at t=" (clock-now) " (" ?why "): score " ?p crlf)
  (rl-episode-end))
