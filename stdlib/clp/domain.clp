;;; domain.clp: a PDDL-like domain model in facts. Part of (require goal-reasoning).
;;;
;;; Objects have types (with super-types; every type is an object); predicates hold over
;;; objects as domain-facts (closed world). An operator's precondition is a tree of
;;; pddl-formula and pddl-predicate facts part-of the operator; a grounding gives the
;;; parameters values, and the rules below keep every grounded node's is-satisfied true to
;;; the current domain-facts, in both directions. A plan action is executable when its
;;; operator's precondition holds under its parameters; a goal of a class with a
;;; precondition is executable when that holds under the goal's params. Effects apply when
;;; an action succeeds: negative effects first, then positive ones.

(defglobal
  ?*SALIENCE-DOMAIN-GROUND* = 4200
  ?*SALIENCE-DOMAIN-CHECK* = 4100)

(deffacts domain-root-type (domain-object-type (name object) (super-type object)))

(deffunction domain-is-a (?type ?ancestor)
  "Whether ?type is ?ancestor or one of its sub-types."
  (bind ?t ?type)
  (loop-for-count (?i 1 100)
    (if (eq ?t ?ancestor) then (return TRUE))
    (if (eq ?t object) then (return FALSE))
    (bind ?next object)
    (do-for-fact ((?d domain-object-type)) (eq ?d:name ?t) (bind ?next ?d:super-type))
    (bind ?t ?next))
  FALSE)

(deffunction domain-objects-of-type (?type)
  "The names of the domain objects of ?type or a sub-type, in the order asserted."
  (bind ?out (create$))
  (do-for-all-facts ((?o domain-object)) (domain-is-a ?o:type ?type)
    (bind ?out (create$ ?out ?o:name)))
  ?out)

(deffunction domain-resolve-args (?names ?constants ?g-names ?g-values)
  "The arguments of an atom or effect: the constant where the name is c, else the value
   the grounding gives the parameter of that name."
  (bind ?out (create$))
  (loop-for-count (?i 1 (length$ ?names))
    (bind ?n (nth$ ?i ?names))
    (if (eq ?n c)
     then (bind ?out (create$ ?out (nth$ ?i ?constants)))
     else (bind ?at (member$ ?n ?g-names))
          (if ?at
           then (bind ?out (create$ ?out (nth$ ?at ?g-values)))
           else (bind ?out (create$ ?out ?n)))))
  ?out)

(deffunction domain-ground (?root ?names ?values)
  "A new grounding of the precondition rooted at ?root; returns its id, or nil when ?root
   has no precondition."
  (if (not (any-factp ((?f pddl-formula)) (eq ?f:part-of ?root))) then (return nil))
  (bind ?id (sym-cat grounding- (gensym*)))
  (assert (pddl-grounding (id ?id) (root ?root) (param-names ?names) (param-values ?values)))
  ?id)

(deffunction domain-drop-grounding (?id)
  (do-for-all-facts ((?g grounded-formula)) (eq ?g:grounding ?id) (retract ?g))
  (do-for-all-facts ((?g pddl-grounding)) (eq ?g:id ?id) (retract ?g)))

(deffunction domain-satisfied (?grounding)
  "Whether the precondition of a grounding holds now (TRUE for nil: no precondition)."
  (if (eq ?grounding nil) then (return TRUE))
  (bind ?root nil)
  (do-for-fact ((?g pddl-grounding)) (eq ?g:id ?grounding) (bind ?root ?g:root))
  (any-factp ((?n grounded-formula))
    (and (eq ?n:grounding ?grounding) (eq ?n:parent ?root) (eq ?n:is-satisfied TRUE))))

;;; Grounding: the precondition tree is copied under each grounding.
;;; In the patterns on grounded-formula, (grounding ?g) comes first: the matcher indexes a
;;; join on the first variable it shares with earlier patterns, and a grounding has a dozen
;;; nodes where a formula id is shared by every grounding of its root (Blocksworld's
;;; episodes take about a quarter fewer instructions so).

(defrule domain-ground-root-formula
  (declare (salience ?*SALIENCE-DOMAIN-GROUND*))
  (pddl-grounding (id ?g) (root ?root))
  (pddl-formula (id ?f) (part-of ?root) (type ?t))
  (not (grounded-formula (grounding ?g) (id ?f)))
  =>
  (assert (grounded-formula (id ?f) (parent ?root) (grounding ?g) (type ?t))))

(defrule domain-ground-sub-formula
  (declare (salience ?*SALIENCE-DOMAIN-GROUND*))
  (grounded-formula (grounding ?g) (id ?parent) (type ~predicate))
  (pddl-formula (id ?f) (part-of ?parent) (type ?t))
  (not (grounded-formula (grounding ?g) (id ?f)))
  =>
  (assert (grounded-formula (id ?f) (parent ?parent) (grounding ?g) (type ?t))))

(defrule domain-ground-predicate
  (declare (salience ?*SALIENCE-DOMAIN-GROUND*))
  (grounded-formula (grounding ?g) (id ?parent) (type ~predicate))
  (pddl-grounding (id ?g) (param-names $?g-names) (param-values $?g-values))
  (pddl-predicate (id ?a) (part-of ?parent) (predicate ?p)
                  (param-names $?names) (param-constants $?constants))
  (not (grounded-formula (grounding ?g) (id ?a)))
  =>
  (bind ?args (domain-resolve-args ?names ?constants ?g-names ?g-values))
  (bind ?sat FALSE)
  (if (eq ?p EQUALITY) then
    (bind ?sat (if (eq (nth$ 1 ?args) (nth$ 2 ?args)) then TRUE else FALSE)))
  (assert (grounded-formula (id ?a) (parent ?parent) (grounding ?g) (type predicate)
                            (predicate ?p) (args ?args) (is-satisfied ?sat))))

;;; Satisfaction, kept true in both directions.

(defrule domain-atom-true
  (declare (salience ?*SALIENCE-DOMAIN-CHECK*))
  ?n <- (grounded-formula (type predicate) (predicate ?p&~EQUALITY) (args $?args)
                          (is-satisfied FALSE))
  (domain-fact (name ?p) (param-values $?args))
  =>
  (modify ?n (is-satisfied TRUE)))

(defrule domain-atom-false
  (declare (salience ?*SALIENCE-DOMAIN-CHECK*))
  ?n <- (grounded-formula (type predicate) (predicate ?p&~EQUALITY) (args $?args)
                          (is-satisfied TRUE))
  (not (domain-fact (name ?p) (param-values $?args)))
  =>
  (modify ?n (is-satisfied FALSE)))

(defrule domain-conjunction-true
  (declare (salience ?*SALIENCE-DOMAIN-CHECK*))
  ?n <- (grounded-formula (grounding ?g) (id ?id) (type conjunction|atom) (is-satisfied FALSE))
  (not (grounded-formula (grounding ?g) (parent ?id) (is-satisfied FALSE)))
  =>
  (modify ?n (is-satisfied TRUE)))

(defrule domain-conjunction-false
  (declare (salience ?*SALIENCE-DOMAIN-CHECK*))
  ?n <- (grounded-formula (grounding ?g) (id ?id) (type conjunction|atom) (is-satisfied TRUE))
  (exists (grounded-formula (grounding ?g) (parent ?id) (is-satisfied FALSE)))
  =>
  (modify ?n (is-satisfied FALSE)))

(defrule domain-disjunction-true
  (declare (salience ?*SALIENCE-DOMAIN-CHECK*))
  ?n <- (grounded-formula (grounding ?g) (id ?id) (type disjunction) (is-satisfied FALSE))
  (exists (grounded-formula (grounding ?g) (parent ?id) (is-satisfied TRUE)))
  =>
  (modify ?n (is-satisfied TRUE)))

(defrule domain-disjunction-false
  (declare (salience ?*SALIENCE-DOMAIN-CHECK*))
  ?n <- (grounded-formula (grounding ?g) (id ?id) (type disjunction) (is-satisfied TRUE))
  (not (grounded-formula (grounding ?g) (parent ?id) (is-satisfied TRUE)))
  =>
  (modify ?n (is-satisfied FALSE)))

(defrule domain-negation-true
  (declare (salience ?*SALIENCE-DOMAIN-CHECK*))
  ?n <- (grounded-formula (grounding ?g) (id ?id) (type negation) (is-satisfied FALSE))
  (not (grounded-formula (grounding ?g) (parent ?id) (is-satisfied TRUE)))
  =>
  (modify ?n (is-satisfied TRUE)))

(defrule domain-negation-false
  (declare (salience ?*SALIENCE-DOMAIN-CHECK*))
  ?n <- (grounded-formula (grounding ?g) (id ?id) (type negation) (is-satisfied TRUE))
  (exists (grounded-formula (grounding ?g) (parent ?id) (is-satisfied TRUE)))
  =>
  (modify ?n (is-satisfied FALSE)))

;;; Plan actions: grounded when they appear; executable while their precondition holds.

(defrule domain-ground-plan-action
  (declare (salience ?*SALIENCE-DOMAIN-GROUND*))
  ?a <- (plan-action (action-name ?op) (precondition nil) (executable FALSE) (state FORMULATED)
                     (param-names $?names) (param-values $?values))
  =>
  (bind ?g (domain-ground ?op ?names ?values))
  (if (eq ?g nil)
   then (modify ?a (executable TRUE) (precondition none))
   else (modify ?a (precondition ?g))))

(defrule domain-plan-action-executable
  (declare (salience ?*SALIENCE-DOMAIN-CHECK*))
  ?a <- (plan-action (action-name ?op) (precondition ?g) (executable FALSE))
  (grounded-formula (grounding ?g) (parent ?op) (is-satisfied TRUE))
  =>
  (modify ?a (executable TRUE)))

(defrule domain-plan-action-not-executable
  (declare (salience ?*SALIENCE-DOMAIN-CHECK*))
  ?a <- (plan-action (action-name ?op) (precondition ?g&~none&~nil) (executable TRUE)
                     (state FORMULATED|PENDING))
  (grounded-formula (grounding ?g) (parent ?op) (is-satisfied FALSE))
  =>
  (modify ?a (executable FALSE)))

;;; Goals of a class with a precondition: is-executable follows it while FORMULATED.

(defrule domain-ground-goal
  (declare (salience ?*SALIENCE-DOMAIN-GROUND*))
  (goal (id ?id) (class ?c) (mode FORMULATED) (params $?params))
  (pddl-formula (part-of ?c))
  (not (goal-grounding (goal-id ?id)))
  =>
  (bind ?names (create$))
  (bind ?values (create$))
  (bind ?i 1)
  (while (< ?i (length$ ?params))
    (bind ?names (create$ ?names (nth$ ?i ?params)))
    (bind ?values (create$ ?values (nth$ (+ ?i 1) ?params)))
    (bind ?i (+ ?i 2)))
  (assert (goal-grounding (goal-id ?id) (grounding (domain-ground ?c ?names ?values)))))

(defrule domain-goal-executable
  (declare (salience ?*SALIENCE-DOMAIN-CHECK*))
  ?goal <- (goal (id ?id) (class ?c) (mode FORMULATED) (is-executable FALSE))
  (goal-grounding (goal-id ?id) (grounding ?g))
  (grounded-formula (grounding ?g) (parent ?c) (is-satisfied TRUE))
  =>
  (modify ?goal (is-executable TRUE)))

(defrule domain-goal-not-executable
  (declare (salience ?*SALIENCE-DOMAIN-CHECK*))
  ?goal <- (goal (id ?id) (class ?c) (mode FORMULATED) (is-executable TRUE))
  (goal-grounding (goal-id ?id) (grounding ?g))
  (grounded-formula (grounding ?g) (parent ?c) (is-satisfied FALSE))
  =>
  (modify ?goal (is-executable FALSE)))

;;; Effects.

(deffunction domain-apply-effects (?op ?names ?values)
  "Applies operator ?op's effects for the given parameters: every NEGATIVE effect whose
   tuple no POSITIVE effect of ?op also yields retracts its domain-fact, then every
   POSITIVE effect asserts one."
  (bind ?added (create$))
  (do-for-all-facts ((?e domain-effect)) (and (eq ?e:part-of ?op) (eq ?e:type POSITIVE))
    (bind ?added (create$ ?added
                          (implode$ (create$ ?e:predicate
                                             (domain-resolve-args ?e:param-names
                                                 ?e:param-constants ?names ?values))))))
  (do-for-all-facts ((?e domain-effect)) (and (eq ?e:part-of ?op) (eq ?e:type NEGATIVE))
    (bind ?args (domain-resolve-args ?e:param-names ?e:param-constants ?names ?values))
    (if (not (member$ (implode$ (create$ ?e:predicate ?args)) ?added)) then
      (do-for-all-facts ((?f domain-fact))
        (and (eq ?f:name ?e:predicate) (eq ?f:param-values ?args))
        (retract ?f))))
  (do-for-all-facts ((?e domain-effect)) (and (eq ?e:part-of ?op) (eq ?e:type POSITIVE))
    (bind ?args (domain-resolve-args ?e:param-names ?e:param-constants ?names ?values))
    (if (not (any-factp ((?f domain-fact))
               (and (eq ?f:name ?e:predicate) (eq ?f:param-values ?args))))
     then (assert (domain-fact (name ?e:predicate) (param-values ?args))))))
