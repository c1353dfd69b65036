;;; goal-trees.clp: compound goals that run their sub-goals. Part of (require goal-reasoning).
;;;
;;; Only ACHIEVE sub-goals take part. A sub-goal finishes its turn when it is EVALUATED; the
;;; parent then retracts it and reacts once its resources are released:
;;;   RUN-ALL-OF-SUBGOALS       one after another, highest priority first; COMPLETED when
;;;                             the last completes, FAILED/REJECTED as soon as one is.
;;;   RUN-ONE-OF-SUBGOALS       highest priority first; COMPLETED with the first to
;;;                             complete, FAILED with the first to fail; a rejected one
;;;                             passes the turn on; REJECTED when all were rejected.
;;;   TRY-ALL-OF-SUBGOALS       highest priority first; COMPLETED with the first to
;;;                             complete; a failed or rejected one passes the turn on; at
;;;                             the end FAILED if any failed, else REJECTED.
;;;   RETRY-SUBGOAL             one sub-goal, tried up to params max-tries times (meta
;;;                             num-tries counts); FAILED (or REJECTED) on the last try.
;;;   TIMEOUT-SUBGOAL           one sub-goal; if it has not finished params timeout seconds
;;;                             after dispatch, it is FAILED with error TIMEOUT.
;;;   CENTRAL-RUN-ALL-OF-SUBGOALS  (the CX's central-run-all) once DISPATCHED, its executable
;;;                             FORMULATED sub-goals are candidates of the selector, as root
;;;                             goals are (goal-select-next); COMPLETED when every sub-goal
;;;                             completed, FAILED/REJECTED as soon as one is. Not with
;;;                             ?*GOAL-SERIAL*.
;;;   RUN-SUBGOALS-IN-PARALLEL  all sub-goals of the highest remaining priority at once, a
;;;                             batch when the previous one is under way; after a failure or
;;;                             rejection the rest are rejected, unless params continue-on
;;;                             REJECTED (tolerates rejections) or FAILED (both); at the end
;;;                             FAILED if any failed, else REJECTED if any was, else COMPLETED.
;;; A compound goal with no sub-goal when SELECTED fails with error NO-SUB-GOALS.

;;; Shared by every sub-type.

(defrule goal-tree-executable
  "A compound root goal is as executable as its first step: selecting it is always possible."
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?g <- (goal (mode FORMULATED) (is-executable FALSE)
              (sub-type ?st&RUN-ALL-OF-SUBGOALS|RUN-ONE-OF-SUBGOALS|TRY-ALL-OF-SUBGOALS|RETRY-SUBGOAL|TIMEOUT-SUBGOAL|RUN-SUBGOALS-IN-PARALLEL|CENTRAL-RUN-ALL-OF-SUBGOALS))
  =>
  (modify ?g (is-executable TRUE)))

(defrule goal-tree-expand
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?g <- (goal (id ?id) (mode SELECTED) (sub-type ?st&RUN-ALL-OF-SUBGOALS|RUN-ONE-OF-SUBGOALS|TRY-ALL-OF-SUBGOALS|RETRY-SUBGOAL|TIMEOUT-SUBGOAL|RUN-SUBGOALS-IN-PARALLEL|CENTRAL-RUN-ALL-OF-SUBGOALS))
  (exists (goal (parent ?id) (type ACHIEVE)))
  =>
  (modify ?g (mode EXPANDED)))

(defrule goal-tree-no-sub-goals
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?g <- (goal (id ?id) (mode SELECTED|EXPANDED) (sub-type ?st&RUN-ALL-OF-SUBGOALS|RUN-ONE-OF-SUBGOALS|TRY-ALL-OF-SUBGOALS|RETRY-SUBGOAL|TIMEOUT-SUBGOAL|RUN-SUBGOALS-IN-PARALLEL|CENTRAL-RUN-ALL-OF-SUBGOALS))
  (not (goal (parent ?id) (type ACHIEVE)))
  =>
  (modify ?g (mode FINISHED) (outcome FAILED) (error NO-SUB-GOALS)))

(defrule goal-tree-retract-evaluated-sub-goal
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  (goal (id ?parent) (sub-type ?st&RUN-ALL-OF-SUBGOALS|RUN-ONE-OF-SUBGOALS|TRY-ALL-OF-SUBGOALS|RETRY-SUBGOAL|TIMEOUT-SUBGOAL|RUN-SUBGOALS-IN-PARALLEL|CENTRAL-RUN-ALL-OF-SUBGOALS))
  ?c <- (goal (parent ?parent) (type ACHIEVE) (mode EVALUATED))
  =>
  (modify ?c (mode RETRACTED)))

(defrule goal-tree-dispatch
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?g <- (goal (mode COMMITTED) (sub-type ?st&RUN-ALL-OF-SUBGOALS|RUN-ONE-OF-SUBGOALS|TRY-ALL-OF-SUBGOALS|RETRY-SUBGOAL|TIMEOUT-SUBGOAL|RUN-SUBGOALS-IN-PARALLEL|CENTRAL-RUN-ALL-OF-SUBGOALS)
              (required-resources $?req) (acquired-resources $?acq&:(subsetp ?req ?acq)))
  =>
  (modify ?g (mode DISPATCHED)))

(defrule goal-tree-select-committed-sub-goal
  "Sequential sub-types run the sub-goal they committed to."
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  (goal (id ?parent) (mode DISPATCHED) (committed-to ?child&~nil)
        (sub-type RUN-ALL-OF-SUBGOALS|RUN-ONE-OF-SUBGOALS|TRY-ALL-OF-SUBGOALS|RETRY-SUBGOAL|TIMEOUT-SUBGOAL))
  ?c <- (goal (id ?child) (parent ?parent) (mode FORMULATED))
  =>
  (modify ?c (mode SELECTED)))

(deffunction goal-tree-has-formulated (?parent)
  (any-factp ((?g goal)) (and (eq ?g:parent ?parent) (eq ?g:type ACHIEVE) (eq ?g:mode FORMULATED))))

(deffunction goal-tree-any-outcome (?parent ?outcome)
  (any-factp ((?g goal)) (and (eq ?g:parent ?parent) (eq ?g:type ACHIEVE) (eq ?g:outcome ?outcome))))

;;; RUN-ALL, RUN-ONE and TRY-ALL commit to the highest-priority FORMULATED sub-goal.

(defrule goal-tree-commit-sequential
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?p <- (goal (id ?parent) (mode EXPANDED)
              (sub-type RUN-ALL-OF-SUBGOALS|RUN-ONE-OF-SUBGOALS|TRY-ALL-OF-SUBGOALS))
  (goal (id ?child) (parent ?parent) (type ACHIEVE) (mode FORMULATED) (priority ?prio))
  (not (goal (parent ?parent) (type ACHIEVE) (mode FORMULATED) (priority ?p2&:(> ?p2 ?prio))))
  =>
  (modify ?p (mode COMMITTED) (committed-to ?child)))

(defrule goal-tree-sequential-exhausted
  "An EXPANDED sequential parent whose sub-goals have all had their turn."
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?p <- (goal (id ?parent) (mode EXPANDED)
              (sub-type RUN-ALL-OF-SUBGOALS|RUN-ONE-OF-SUBGOALS|TRY-ALL-OF-SUBGOALS))
  (exists (goal (parent ?parent) (type ACHIEVE)))
  (not (goal (parent ?parent) (type ACHIEVE) (mode ~RETRACTED)))
  =>
  (modify ?p (mode FINISHED)
             (outcome (if (goal-tree-any-outcome ?parent FAILED) then FAILED else REJECTED))))

(defrule goal-tree-run-all-sub-goal-done
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?p <- (goal (id ?parent) (sub-type RUN-ALL-OF-SUBGOALS) (mode DISPATCHED) (committed-to ?child))
  (goal (id ?child) (parent ?parent) (mode RETRACTED) (outcome ?o) (acquired-resources))
  =>
  (switch ?o
    (case COMPLETED then
      (if (goal-tree-has-formulated ?parent)
       then (modify ?p (mode EXPANDED) (committed-to nil))
       else (modify ?p (mode FINISHED) (outcome COMPLETED))))
    (case FAILED then (modify ?p (mode FINISHED) (outcome FAILED) (error SUB-GOAL-FAILED ?child)))
    (default (modify ?p (mode FINISHED) (outcome REJECTED) (error SUB-GOAL-REJECTED ?child)))))

(defrule goal-tree-run-one-sub-goal-done
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?p <- (goal (id ?parent) (sub-type RUN-ONE-OF-SUBGOALS) (mode DISPATCHED) (committed-to ?child))
  (goal (id ?child) (parent ?parent) (mode RETRACTED) (outcome ?o) (acquired-resources))
  =>
  (switch ?o
    (case COMPLETED then (modify ?p (mode FINISHED) (outcome COMPLETED)))
    (case FAILED then (modify ?p (mode FINISHED) (outcome FAILED) (error SUB-GOAL-FAILED ?child)))
    (default
      (if (goal-tree-has-formulated ?parent)
       then (modify ?p (mode EXPANDED) (committed-to nil))
       else (modify ?p (mode FINISHED) (outcome REJECTED) (error ALL-SUB-GOALS-REJECTED))))))

(defrule goal-tree-try-all-sub-goal-done
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?p <- (goal (id ?parent) (sub-type TRY-ALL-OF-SUBGOALS) (mode DISPATCHED) (committed-to ?child))
  (goal (id ?child) (parent ?parent) (mode RETRACTED) (outcome ?o) (acquired-resources))
  =>
  (if (eq ?o COMPLETED)
   then (modify ?p (mode FINISHED) (outcome COMPLETED))
   else (if (goal-tree-has-formulated ?parent)
         then (modify ?p (mode EXPANDED) (committed-to nil))
         else (if (goal-tree-any-outcome ?parent FAILED)
               then (modify ?p (mode FINISHED) (outcome FAILED) (error ALL-SUB-GOALS-FAILED))
               else (modify ?p (mode FINISHED) (outcome REJECTED) (error ALL-SUB-GOALS-REJECTED))))))

;;; RETRY-SUBGOAL

(defrule goal-tree-retry-check
  (declare (salience (+ ?*SALIENCE-GOAL-TREE* 1)))
  ?p <- (goal (id ?parent) (sub-type RETRY-SUBGOAL) (mode SELECTED) (params $?params))
  =>
  (bind ?max (goal-param ?params max-tries))
  (bind ?n 0)
  (do-for-all-facts ((?c goal)) (and (eq ?c:parent ?parent) (eq ?c:type ACHIEVE)) (bind ?n (+ ?n 1)))
  (if (or (not (integerp ?max)) (< ?max 1))
   then (goal-error ?parent "RETRY-SUBGOAL needs params max-tries N with N >= 1")
        (modify ?p (mode FINISHED) (outcome FAILED) (error INVALID-PARAMETERS))
   else (if (> ?n 1) then
          (modify ?p (mode FINISHED) (outcome FAILED) (error TOO-MANY-SUBGOALS)))))

(defrule goal-tree-retry-commit
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?p <- (goal (id ?parent) (sub-type RETRY-SUBGOAL) (mode EXPANDED) (meta $?meta))
  (goal (id ?child) (parent ?parent) (type ACHIEVE) (mode FORMULATED))
  =>
  (bind ?tries (goal-param ?meta num-tries))
  (if (not (integerp ?tries)) then (bind ?tries 0))
  (modify ?p (mode COMMITTED) (committed-to ?child)
             (meta (goal-meta-set ?meta num-tries (+ ?tries 1)))))

(defrule goal-tree-retry-sub-goal-done
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?p <- (goal (id ?parent) (sub-type RETRY-SUBGOAL) (mode DISPATCHED) (committed-to ?child)
              (params $?params) (meta $?meta))
  ?c <- (goal (id ?child) (parent ?parent) (mode RETRACTED) (outcome ?o) (acquired-resources))
  =>
  (if (eq ?o COMPLETED)
   then (modify ?p (mode FINISHED) (outcome COMPLETED))
   else (if (< (goal-param ?meta num-tries) (goal-param ?params max-tries))
         then (do-for-all-facts ((?a plan-action)) (eq ?a:goal-id ?child) (retract ?a))
              (do-for-all-facts ((?pl plan)) (eq ?pl:goal-id ?child) (retract ?pl))
              (modify ?c (mode FORMULATED) (outcome UNKNOWN) (committed-to nil) (error))
              (modify ?p (mode EXPANDED) (committed-to nil))
         else (modify ?p (mode FINISHED) (outcome ?o) (error MAX-TRIES-REACHED ?child)))))

;;; TIMEOUT-SUBGOAL

(defrule goal-tree-timeout-check
  (declare (salience (+ ?*SALIENCE-GOAL-TREE* 1)))
  ?p <- (goal (id ?parent) (sub-type TIMEOUT-SUBGOAL) (mode SELECTED) (params $?params))
  =>
  (bind ?timeout (goal-param ?params timeout))
  (bind ?n 0)
  (do-for-all-facts ((?c goal)) (and (eq ?c:parent ?parent) (eq ?c:type ACHIEVE)) (bind ?n (+ ?n 1)))
  (if (or (not (numberp ?timeout)) (<= ?timeout 0))
   then (goal-error ?parent "TIMEOUT-SUBGOAL needs params timeout T with T > 0")
        (modify ?p (mode FINISHED) (outcome FAILED) (error INVALID-PARAMETERS))
   else (if (> ?n 1) then
          (modify ?p (mode FINISHED) (outcome FAILED) (error TOO-MANY-SUBGOALS)))))

(defrule goal-tree-timeout-commit
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?p <- (goal (id ?parent) (sub-type TIMEOUT-SUBGOAL) (mode EXPANDED) (meta $?meta))
  (goal (id ?child) (parent ?parent) (type ACHIEVE) (mode FORMULATED))
  =>
  (modify ?p (mode COMMITTED) (committed-to ?child)))

(defrule goal-tree-timeout-start
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?p <- (goal (id ?parent) (sub-type TIMEOUT-SUBGOAL) (mode DISPATCHED) (params $?params)
              (meta $?meta&:(not (goal-param-present ?meta start-time))))
  =>
  (bind ?now (clock-now))
  (clock-at (+ ?now (goal-param ?params timeout)) (sym-cat timeout- ?parent))
  (modify ?p (meta (goal-meta-set ?meta start-time ?now))))

(defrule goal-tree-timeout-expired
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  (goal (id ?parent) (sub-type TIMEOUT-SUBGOAL) (mode DISPATCHED) (committed-to ?child)
        (params $?params) (meta $?meta&:(goal-param-present ?meta start-time)))
  (clock (now ?now&:(>= ?now (+ (goal-param ?meta start-time) (goal-param ?params timeout)))))
  ?c <- (goal (id ?child) (mode ~FINISHED&~EVALUATED&~RETRACTED))
  =>
  (do-for-all-facts ((?a plan-action))
    (and (eq ?a:goal-id ?child) (member$ ?a:state (create$ PENDING RUNNING)))
    (modify ?a (state FAILED) (error-msg "interrupted by a timeout")))
  (modify ?c (mode FINISHED) (outcome FAILED) (error TIMEOUT)))

(defrule goal-tree-timeout-sub-goal-done
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?p <- (goal (id ?parent) (sub-type TIMEOUT-SUBGOAL) (mode DISPATCHED) (committed-to ?child))
  (goal (id ?child) (parent ?parent) (mode RETRACTED) (outcome ?o) (error $?err) (acquired-resources))
  =>
  (if (eq ?o COMPLETED)
   then (modify ?p (mode FINISHED) (outcome COMPLETED))
   else (modify ?p (mode FINISHED) (outcome ?o)
                   (error (if (member$ TIMEOUT ?err) then TIMEOUT else SUB-GOAL-FAILED) ?child))))

;;; CENTRAL-RUN-ALL-OF-SUBGOALS: the selector picks the sub-goals (goals.clp).

(defrule goal-tree-central-commit
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?p <- (goal (id ?parent) (sub-type CENTRAL-RUN-ALL-OF-SUBGOALS) (mode EXPANDED))
  =>
  (modify ?p (mode COMMITTED)))

(defrule goal-tree-central-sub-goal-failed
  (declare (salience (+ ?*SALIENCE-GOAL-TREE* 1)))
  ?p <- (goal (id ?parent) (sub-type CENTRAL-RUN-ALL-OF-SUBGOALS) (mode DISPATCHED))
  (goal (id ?child) (parent ?parent) (type ACHIEVE) (mode RETRACTED) (outcome ?o&FAILED|REJECTED)
        (acquired-resources))
  =>
  (modify ?p (mode FINISHED) (outcome ?o)
             (error (if (eq ?o FAILED) then SUB-GOAL-FAILED else SUB-GOAL-REJECTED) ?child)))

(defrule goal-tree-central-all-done
  (declare (salience (- ?*SALIENCE-GOAL-TREE* 1)))
  ?p <- (goal (id ?parent) (sub-type CENTRAL-RUN-ALL-OF-SUBGOALS) (mode DISPATCHED))
  (not (goal (parent ?parent) (type ACHIEVE) (mode ~RETRACTED)))
  (not (goal (parent ?parent) (type ACHIEVE) (mode RETRACTED) (acquired-resources ? $?)))
  =>
  (modify ?p (mode FINISHED) (outcome COMPLETED)))

;;; RUN-SUBGOALS-IN-PARALLEL

(defrule goal-tree-parallel-commit
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  ?p <- (goal (id ?parent) (sub-type RUN-SUBGOALS-IN-PARALLEL) (mode EXPANDED))
  =>
  (modify ?p (mode COMMITTED)))

(defrule goal-tree-parallel-select-batch
  (declare (salience ?*SALIENCE-GOAL-TREE*))
  (goal (id ?parent) (sub-type RUN-SUBGOALS-IN-PARALLEL) (mode DISPATCHED))
  (goal (parent ?parent) (type ACHIEVE) (mode FORMULATED) (priority ?prio))
  (not (goal (parent ?parent) (type ACHIEVE) (mode FORMULATED) (priority ?p2&:(> ?p2 ?prio))))
  (not (goal (parent ?parent) (type ACHIEVE) (mode SELECTED|EXPANDED|COMMITTED)))
  =>
  (delayed-do-for-all-facts ((?c goal))
    (and (eq ?c:parent ?parent) (eq ?c:type ACHIEVE) (eq ?c:mode FORMULATED) (= ?c:priority ?prio))
    (modify ?c (mode SELECTED))))

(defrule goal-tree-parallel-stop-after-failure
  "Before the next batch is selected: a sub-goal that finished FAILED or REJECTED stops the
   ones not started yet."
  (declare (salience (+ ?*SALIENCE-GOAL-TREE* 1)))
  (goal (id ?parent) (sub-type RUN-SUBGOALS-IN-PARALLEL) (mode DISPATCHED) (params $?params))
  (goal (parent ?parent) (type ACHIEVE) (mode FINISHED|EVALUATED|RETRACTED)
        (outcome ?o&FAILED|REJECTED))
  (test (not (or (eq (goal-param ?params continue-on) FAILED)
                 (and (eq ?o REJECTED) (eq (goal-param ?params continue-on) REJECTED)))))
  ?c <- (goal (parent ?parent) (type ACHIEVE) (mode FORMULATED))
  =>
  (modify ?c (mode FINISHED) (outcome REJECTED) (error PARALLEL-STOPPED)))

(defrule goal-tree-parallel-all-done
  (declare (salience (- ?*SALIENCE-GOAL-TREE* 1)))
  ?p <- (goal (id ?parent) (sub-type RUN-SUBGOALS-IN-PARALLEL) (mode DISPATCHED))
  (not (goal (parent ?parent) (type ACHIEVE) (mode ~RETRACTED)))
  (not (goal (parent ?parent) (type ACHIEVE) (mode RETRACTED) (acquired-resources ? $?)))
  =>
  (if (goal-tree-any-outcome ?parent FAILED)
   then (modify ?p (mode FINISHED) (outcome FAILED) (error SUB-GOAL-FAILED))
   else (if (goal-tree-any-outcome ?parent REJECTED)
         then (modify ?p (mode FINISHED) (outcome REJECTED) (error SUB-GOAL-REJECTED))
         else (modify ?p (mode FINISHED) (outcome COMPLETED)))))

;;; Helpers that assert goal trees. The parent gets the id prefix of its sub-type; the
;;; sub-goals (goal ids already asserted as FORMULATED goals without parent) are attached
;;; with descending priorities n, n-1, ..., 1 in argument order (0 for parallel, retry and
;;; timeout), so the first one runs first.

(deffunction goal-tree-attach (?parent ?children ?descending)
  (bind ?n (length$ ?children))
  (bind ?i 0)
  (foreach ?child ?children
    (do-for-fact ((?g goal)) (eq ?g:id ?child)
      (modify ?g (parent ?parent) (priority (if ?descending then (- ?n ?i) else 0.0))))
    (bind ?i (+ ?i 1)))
  ?parent)

(deffunction goal-tree-assert (?sub-type ?prefix ?class ?params ?children ?descending)
  (bind ?id (sym-cat ?prefix (gensym*)))
  (assert (goal (id ?id) (class ?class) (sub-type ?sub-type) (mode FORMULATED) (params ?params)))
  (goal-tree-attach ?id ?children ?descending))

(deffunction goal-tree-assert-run-all (?class $?children)
  (goal-tree-assert RUN-ALL-OF-SUBGOALS RUN-ALL- ?class (create$) ?children TRUE))

(deffunction goal-tree-assert-run-one (?class $?children)
  (goal-tree-assert RUN-ONE-OF-SUBGOALS RUN-ONE- ?class (create$) ?children TRUE))

(deffunction goal-tree-assert-try-all (?class $?children)
  (goal-tree-assert TRY-ALL-OF-SUBGOALS TRY-ALL- ?class (create$) ?children TRUE))

(deffunction goal-tree-assert-retry (?class ?max-tries ?child)
  (goal-tree-assert RETRY-SUBGOAL RETRY- ?class (create$ max-tries ?max-tries) (create$ ?child) FALSE))

(deffunction goal-tree-assert-timeout (?class ?timeout ?child)
  (goal-tree-assert TIMEOUT-SUBGOAL TIMEOUT- ?class (create$ timeout ?timeout) (create$ ?child) FALSE))

(deffunction goal-tree-assert-run-parallel (?class ?continue-on $?children)
  (goal-tree-assert RUN-SUBGOALS-IN-PARALLEL RUN-PARALLEL- ?class (create$ continue-on ?continue-on)
                    ?children FALSE))

(deffunction goal-tree-assert-central-run-all (?class $?children)
  "A CENTRAL-RUN-ALL-OF-SUBGOALS goal over ?children (their priorities are kept)."
  (bind ?id (sym-cat CENTRAL-RUN-ALL- (gensym*)))
  (assert (goal (id ?id) (class ?class) (sub-type CENTRAL-RUN-ALL-OF-SUBGOALS) (mode FORMULATED)))
  (foreach ?child ?children
    (do-for-fact ((?g goal)) (eq ?g:id ?child) (modify ?g (parent ?id))))
  ?id)
