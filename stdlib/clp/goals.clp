;;; goals.clp: the goal lifecycle, in the style of the CLIPS Executive.
;;;
;;; A goal moves FORMULATED -> SELECTED -> EXPANDED -> COMMITTED -> DISPATCHED -> FINISHED
;;; -> EVALUATED -> RETRACTED; then it is deleted with its plans and sub-goals. Who moves
;;; what:
;;;   the domain    formulates goals (and may declare their classes with goal-class), and
;;;                 expands a SELECTED leaf goal: asserts a plan with plan-actions and sets
;;;                 the goal EXPANDED;
;;;   this library  guards every transition, checks goals against their classes, selects
;;;                 (through the swappable selector, see goal-select-next), commits a leaf
;;;                 to its plan, locks resources, dispatches, runs the plan (plans.clp),
;;;                 finishes, evaluates, retracts and cleans up; compound goals run their
;;;                 sub-goals (goal-trees.clp).
;;; Part of the clipsx goal-reasoning library: load with (require goal-reasoning).

(defglobal
  ?*SALIENCE-GOAL-GUARD* = 9500
  ?*SALIENCE-GOAL-RESOURCES* = 9400
  ?*SALIENCE-GOAL-CHECK* = 600
  ?*SALIENCE-GOAL-EXECUTABLE-CHECK* = 450
  ?*SALIENCE-GOAL-TREE* = 300
  ?*SALIENCE-GOAL-COMMIT* = 250
  ?*SALIENCE-GOAL-EVALUATE-GENERIC* = -1
  ?*SALIENCE-GOAL-CLEANUP* = -100
  ?*SALIENCE-GOAL-SELECT* = -500
  ?*SALIENCE-GOAL-UNEXPANDED* = -5000
  ; Which selector goal-select-next asks: the deffunction goal-select-<name>.
  ; clipsx run --selector NAME sets it; priority (also called central) and random are
  ; provided here.
  ?*GOAL-SELECTOR* = priority
  ; TRUE: one root goal at a time (a single-robot agent); FALSE: select again as soon as
  ; the last selected goal is dispatched.
  ?*GOAL-SERIAL* = FALSE
  ; Print a line for each selection and each outcome.
  ?*GOAL-TRACE* = TRUE
  ; The selector deffunction goal-select-next last found (internal).
  ?*GOAL-SELECTOR-FOUND* = nil)

;;; The legal transitions. Besides the lifecycle itself: a goal may be rejected (or fail)
;;; before it is dispatched; a compound parent returns to EXPANDED for its next sub-goal; a
;;; retried sub-goal starts again from FORMULATED.
(deffacts goal-transitions
  (goal-transition FORMULATED SELECTED)
  (goal-transition SELECTED EXPANDED)
  (goal-transition EXPANDED COMMITTED)
  (goal-transition COMMITTED DISPATCHED)
  (goal-transition DISPATCHED FINISHED)
  (goal-transition FINISHED EVALUATED)
  (goal-transition EVALUATED RETRACTED)
  (goal-transition FORMULATED FINISHED)
  (goal-transition SELECTED FINISHED)
  (goal-transition EXPANDED FINISHED)
  (goal-transition COMMITTED FINISHED)
  (goal-transition COMMITTED EXPANDED)
  (goal-transition DISPATCHED EXPANDED)
  (goal-transition SELECTED FORMULATED)
  (goal-transition EXPANDED FORMULATED)
  (goal-transition EVALUATED FORMULATED)
  (goal-transition RETRACTED FORMULATED))

;;; Helpers

(deffunction goal-error (?id ?text)
  "Reports a misuse of the library or an illegal transition of goal ?id."
  (printout werror "[GOAL] goal " ?id ": " ?text "." crlf))

(deffunction goal-trace (?text)
  (if ?*GOAL-TRACE* then (printout t "[goal] t=" (clock-now) " " ?text crlf)))

(deffunction goal-param (?params ?name)
  "The value after key ?name in a key/value list such as (wp W1 target C-CS1), or FALSE."
  (bind ?i 1)
  (while (< ?i (length$ ?params))
    (if (eq (nth$ ?i ?params) ?name) then (return (nth$ (+ ?i 1) ?params)))
    (bind ?i (+ ?i 2)))
  FALSE)

(deffunction goal-param-present (?params ?name)
  (bind ?i 1)
  (while (< ?i (length$ ?params))
    (if (eq (nth$ ?i ?params) ?name) then (return TRUE))
    (bind ?i (+ ?i 2)))
  FALSE)

(deffunction goal-meta-set (?meta ?key ?value)
  "?meta with key ?key set to ?value."
  (bind ?i 1)
  (while (< ?i (length$ ?meta))
    (if (eq (nth$ ?i ?meta) ?key) then (return (replace$ ?meta (+ ?i 1) (+ ?i 1) ?value)))
    (bind ?i (+ ?i 2)))
  (create$ ?meta ?key ?value))

;;; Rules test these sub-types with literal constraints (?st&nil|SIMPLE and the list below),
;;; which match without a function call on every change of a goal: keep them in step.

(deffunction goal-leaf-sub-type (?sub-type)
  (or (eq ?sub-type nil) (eq ?sub-type SIMPLE)))

(deffunction goal-compound-sub-type (?sub-type)
  (if (member$ ?sub-type (create$ RUN-ALL-OF-SUBGOALS RUN-ONE-OF-SUBGOALS TRY-ALL-OF-SUBGOALS
                                   RETRY-SUBGOAL TIMEOUT-SUBGOAL RUN-SUBGOALS-IN-PARALLEL
                                   CENTRAL-RUN-ALL-OF-SUBGOALS))
   then TRUE else FALSE))

(deffunction goal-retract-tree (?id)
  "Deletes goal ?id, its sub-goals, plans, plan actions, groundings and locks."
  (do-for-all-facts ((?c goal)) (eq ?c:parent ?id) (goal-retract-tree ?c:id))
  (do-for-all-facts ((?a plan-action)) (eq ?a:goal-id ?id)
    (if (neq ?a:precondition nil) then (domain-drop-grounding ?a:precondition))
    (retract ?a))
  (do-for-all-facts ((?p plan)) (eq ?p:goal-id ?id) (retract ?p))
  (do-for-all-facts ((?g goal-grounding)) (eq ?g:goal-id ?id)
    (domain-drop-grounding ?g:grounding)
    (retract ?g))
  (do-for-all-facts ((?l resource-lock)) (eq ?l:owner ?id) (retract ?l))
  (do-for-all-facts ((?s goal-mode-seen)) (eq ?s:id ?id) (retract ?s))
  (do-for-all-facts ((?g goal)) (eq ?g:id ?id) (retract ?g)))

;;; The guard: every mode change is checked against the legal transitions; an illegal one
;;; is reported and undone.

(defrule goal-guard-first-mode
  (declare (salience ?*SALIENCE-GOAL-GUARD*))
  ?g <- (goal (id ?id) (mode ?m))
  (not (goal-mode-seen (id ?id)))
  =>
  (if (neq ?m FORMULATED) then
    (goal-error ?id (str-cat "asserted in mode " ?m "; a goal starts FORMULATED"))
    (modify ?g (mode FORMULATED)))
  (assert (goal-mode-seen (id ?id) (mode FORMULATED))))

(defrule goal-guard-legal-transition
  (declare (salience ?*SALIENCE-GOAL-GUARD*))
  ?s <- (goal-mode-seen (id ?id) (mode ?old))
  (goal (id ?id) (mode ?new&~?old) (parent ?parent))
  (goal-transition ?old ?new)
  =>
  (if (and (eq ?new SELECTED) (neq ?parent nil)) then
    (goal-trace (str-cat "SELECTED " ?id " (sub-goal of " ?parent ")")))
  (modify ?s (mode ?new)))

(defrule goal-guard-illegal-transition
  (declare (salience ?*SALIENCE-GOAL-GUARD*))
  (goal-mode-seen (id ?id) (mode ?old))
  ?g <- (goal (id ?id) (mode ?new&~?old))
  (not (goal-transition ?old ?new))
  =>
  (goal-error ?id (str-cat "illegal mode transition " ?old " -> " ?new))
  (modify ?g (mode ?old)))

(defrule goal-guard-leaf-rejected-after-dispatch
  "A leaf goal can be rejected before it runs, not once it is dispatched."
  (declare (salience (+ ?*SALIENCE-GOAL-GUARD* 1)))
  (goal-mode-seen (id ?id) (mode DISPATCHED))
  ?g <- (goal (id ?id) (sub-type ?st&nil|SIMPLE) (mode FINISHED)
              (outcome REJECTED))
  =>
  (goal-error ?id "a dispatched goal cannot be REJECTED, only COMPLETED or FAILED")
  (modify ?g (outcome FAILED)))

(defrule goal-guard-dispatch-needs-resources
  (declare (salience (+ ?*SALIENCE-GOAL-GUARD* 1)))
  (goal-mode-seen (id ?id) (mode COMMITTED))
  ?g <- (goal (id ?id) (mode DISPATCHED) (required-resources $?req)
              (acquired-resources $?acq&:(not (subsetp ?req ?acq))))
  =>
  (goal-error ?id (str-cat "dispatched without its resources " (implode$ ?req)))
  (modify ?g (mode COMMITTED)))

;;; Checks of goals against their declared classes (once any goal-class is declared).

(defrule goal-check-unknown-class
  (declare (salience ?*SALIENCE-GOAL-CHECK*))
  (exists (goal-class))
  ?g <- (goal (id ?id) (class ?c) (sub-type ?st&nil|SIMPLE) (mode FORMULATED))
  (not (goal-class (class ?c)))
  =>
  (goal-error ?id (str-cat "unknown goal class " ?c))
  (modify ?g (mode FINISHED) (outcome REJECTED) (error UNKNOWN-GOAL-CLASS ?c)))

(defrule goal-check-missing-parameter
  (declare (salience ?*SALIENCE-GOAL-CHECK*))
  ?g <- (goal (id ?id) (class ?c) (mode FORMULATED) (params $?params))
  (goal-class (class ?c) (param-names $? ?p&:(not (goal-param-present ?params ?p)) $?))
  =>
  (goal-error ?id (str-cat "class " ?c " needs parameter " ?p ", which params does not give"))
  (modify ?g (mode FINISHED) (outcome REJECTED) (error MISSING-PARAMETER ?p)))

;;; Selection: when no goal is being selected, expanded or committed (with ?*GOAL-SERIAL*:
;;; when no root goal is under way at all), the selector picks one executable FORMULATED
;;; root goal.

(deffunction goal-central-parent (?parent)
  "Whether ?parent is a DISPATCHED CENTRAL-RUN-ALL-OF-SUBGOALS goal, whose sub-goals the
   selector chooses (goal-trees.clp)."
  (any-factp ((?p goal))
    (and (eq ?p:id ?parent) (eq ?p:mode DISPATCHED) (eq ?p:sub-type CENTRAL-RUN-ALL-OF-SUBGOALS))))

(deffunction goal-selection-candidates ()
  "The ids of the goals a selector may choose: executable FORMULATED root goals and
   executable FORMULATED sub-goals of DISPATCHED CENTRAL-RUN-ALL-OF-SUBGOALS goals, in the
   order they were asserted."
  (bind ?ids (create$))
  (do-for-all-facts ((?g goal))
    (and (eq ?g:mode FORMULATED) (eq ?g:is-executable TRUE)
         (or (eq ?g:parent nil) (goal-central-parent ?g:parent)))
    (bind ?ids (create$ ?ids ?g:id)))
  ?ids)

(deffunction goal-priority (?id)
  (bind ?p 0)
  (do-for-fact ((?g goal)) (eq ?g:id ?id) (bind ?p ?g:priority))
  ?p)

(deffunction goal-select-priority (?candidates)
  "The highest-priority candidate; the first asserted among equals."
  (bind ?best FALSE)
  (bind ?best-priority 0)
  (foreach ?id ?candidates
    (bind ?p (goal-priority ?id))
    (if (or (not ?best) (> ?p ?best-priority)) then
      (bind ?best ?id)
      (bind ?best-priority ?p)))
  ?best)

(deffunction goal-select-central (?candidates)
  "The central agent's choice: the priority selector (the name RCLL and RL tables use)."
  (goal-select-priority ?candidates))

(deffunction goal-select-random (?candidates)
  "A candidate drawn uniformly with (random)."
  (nth$ (random 1 (length$ ?candidates)) ?candidates))

(deffunction goal-select-next ()
  "The selection step: asks the selector ?*GOAL-SELECTOR* (the deffunction
   goal-select-<name>, given the candidates' ids) which goal to pursue; FALSE for none.
   A domain plugs in its own selector by defining goal-select-<name> and setting
   ?*GOAL-SELECTOR* to <name>."
  (bind ?candidates (goal-selection-candidates))
  (if (= (length$ ?candidates) 0) then (return FALSE))
  (bind ?selector (sym-cat goal-select- ?*GOAL-SELECTOR*))
  ; the selector's deffunction is looked up once per selector name (the list is long)
  (if (neq ?selector ?*GOAL-SELECTOR-FOUND*) then
    (if (not (member$ ?selector (get-deffunction-list *))) then
      (if (not (member$ (sym-cat MAIN:: ?selector) (get-deffunction-list *))) then
        (printout werror "[GOAL] unknown selector " ?*GOAL-SELECTOR* ": no deffunction "
                  ?selector "." crlf)
        (return FALSE)))
    (bind ?*GOAL-SELECTOR-FOUND* ?selector))
  (bind ?chosen (funcall ?selector ?candidates))
  (if (and ?chosen (not (member$ ?chosen ?candidates))) then
    (printout werror "[GOAL] selector " ?*GOAL-SELECTOR* " chose " ?chosen
              ", which is not a candidate." crlf)
    (return FALSE))
  ?chosen)

(deffunction goal-select-and-mark ()
  (bind ?id (goal-select-next))
  (if ?id then
    (do-for-fact ((?g goal)) (eq ?g:id ?id)
      ; a sub-goal's selection is traced by the guard (goal-guard-legal-transition)
      (if (eq ?g:parent nil) then
        (goal-trace (str-cat "SELECTED " ?id " (" ?g:class
                             (if (> (length$ ?g:params) 0) then " " else "")
                             (implode$ ?g:params) ") priority " ?g:priority)))
      (modify ?g (mode SELECTED)))))

(defrule goal-select
  (declare (salience ?*SALIENCE-GOAL-SELECT*))
  (test (not ?*GOAL-SERIAL*))
  (exists (goal (mode FORMULATED) (is-executable TRUE) (parent nil)))
  (not (goal (mode SELECTED|EXPANDED|COMMITTED)))
  =>
  (goal-select-and-mark))

(defrule goal-select-central-sub-goal
  "A sub-goal of a CENTRAL-RUN-ALL-OF-SUBGOALS goal is a candidate like a root goal."
  (declare (salience ?*SALIENCE-GOAL-SELECT*))
  (test (not ?*GOAL-SERIAL*))
  (goal (id ?parent) (sub-type CENTRAL-RUN-ALL-OF-SUBGOALS) (mode DISPATCHED))
  (exists (goal (parent ?parent) (mode FORMULATED) (is-executable TRUE)))
  (not (goal (mode SELECTED|EXPANDED|COMMITTED)))
  =>
  (goal-select-and-mark))

(defrule goal-select-serial
  (declare (salience ?*SALIENCE-GOAL-SELECT*))
  (test (eq ?*GOAL-SERIAL* TRUE))
  (exists (goal (mode FORMULATED) (is-executable TRUE) (parent nil)))
  (not (goal (parent nil) (mode ~FORMULATED&~RETRACTED)))
  =>
  (goal-select-and-mark))

;;; Leaf goals: a SELECTED goal the domain did not expand is rejected; an EXPANDED goal
;;; commits to its cheapest plan, locks its resources and is dispatched.

(defrule goal-unexpanded
  (declare (salience ?*SALIENCE-GOAL-UNEXPANDED*))
  ?g <- (goal (id ?id) (class ?c) (mode SELECTED) (sub-type ?st&nil|SIMPLE))
  (not (goal (parent ?id)))
  =>
  (goal-error ?id (str-cat "was selected, but no rule expanded it (class " ?c ")"))
  (modify ?g (mode FINISHED) (outcome REJECTED) (error NOT-EXPANDED)))

(defrule goal-commit-to-plan
  (declare (salience ?*SALIENCE-GOAL-COMMIT*))
  ?g <- (goal (id ?id) (mode EXPANDED) (sub-type ?st&nil|SIMPLE))
  (plan (id ?plan) (goal-id ?id) (cost ?cost))
  (not (plan (goal-id ?id) (cost ?c2&:(< ?c2 ?cost))))
  =>
  (modify ?g (mode COMMITTED) (committed-to ?plan)))

(defrule goal-expanded-without-plan
  (declare (salience ?*SALIENCE-GOAL-UNEXPANDED*))
  ?g <- (goal (id ?id) (mode EXPANDED) (sub-type ?st&nil|SIMPLE))
  (not (plan (goal-id ?id)))
  =>
  (goal-error ?id "is EXPANDED but has no plan")
  (modify ?g (mode FINISHED) (outcome FAILED) (error NO-PLAN)))

(defrule goal-acquire-resources
  "On COMMITTED, each required resource is locked; if another goal holds one, the goal is
   rejected and its partial locks released."
  (declare (salience ?*SALIENCE-GOAL-RESOURCES*))
  ?g <- (goal (id ?id) (mode COMMITTED) (required-resources $?req) (acquired-resources $?acq))
  (test (not (subsetp ?req ?acq)))
  =>
  (bind ?got ?acq)
  (bind ?refused FALSE)
  (foreach ?r ?req
    (if (and (not ?refused) (not (member$ ?r ?got))) then
      (if (any-factp ((?l resource-lock)) (and (eq ?l:resource ?r) (neq ?l:owner ?id)))
       then (bind ?refused ?r)
       else (assert (resource-lock (resource ?r) (owner ?id)))
            (bind ?got (create$ ?got ?r)))))
  (if ?refused
   then (do-for-all-facts ((?l resource-lock)) (eq ?l:owner ?id) (retract ?l))
        (modify ?g (mode FINISHED) (outcome REJECTED) (acquired-resources)
                   (error RESOURCE-LOCKED ?refused))
   else (modify ?g (acquired-resources ?got))))

(defrule goal-release-resources
  (declare (salience ?*SALIENCE-GOAL-RESOURCES*))
  ?g <- (goal (id ?id) (mode RETRACTED) (acquired-resources $?acq&:(> (length$ ?acq) 0)))
  =>
  (do-for-all-facts ((?l resource-lock)) (eq ?l:owner ?id) (retract ?l))
  (modify ?g (acquired-resources)))

(defrule goal-dispatch-leaf
  (declare (salience ?*SALIENCE-GOAL-COMMIT*))
  ?g <- (goal (id ?id) (mode COMMITTED) (sub-type ?st&nil|SIMPLE)
              (committed-to ?plan&~nil) (required-resources $?req)
              (acquired-resources $?acq&:(subsetp ?req ?acq)))
  =>
  (modify ?g (mode DISPATCHED)))

;;; Evaluation and cleanup.

(defrule goal-evaluate-generic
  "Domains evaluate FINISHED goals with rules of higher salience; this one only moves on."
  (declare (salience ?*SALIENCE-GOAL-EVALUATE-GENERIC*))
  ?g <- (goal (id ?id) (mode FINISHED) (outcome ?o) (error $?err))
  =>
  (goal-trace (str-cat ?o " " ?id (if (> (length$ ?err) 0) then (str-cat " " (implode$ ?err)) else "")))
  (modify ?g (mode EVALUATED)))

(defrule goal-retract-evaluated-root
  (declare (salience ?*SALIENCE-GOAL-CLEANUP*))
  ?g <- (goal (id ?id) (parent nil) (mode EVALUATED))
  =>
  (modify ?g (mode RETRACTED)))

(defrule goal-delete-retracted-root
  (declare (salience ?*SALIENCE-GOAL-CLEANUP*))
  (goal (id ?id) (parent nil) (mode RETRACTED) (acquired-resources))
  =>
  (goal-retract-tree ?id))
