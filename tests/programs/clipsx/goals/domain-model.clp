; The domain model: a precondition with a conjunction, a disjunction and a negation decides
; both a goal's is-executable and its action's; effects retract and assert domain facts
; when the action succeeds. A robot moves between rooms joined one way or the other, unless
; the target is blocked.
(load* "data/tasks.clp")
(deffacts rooms
  (domain-object-type (name room))
  (domain-object-type (name robot))
  (domain-object (name r1) (type robot))
  (domain-object (name hall) (type room))
  (domain-object (name lab) (type room))
  (domain-object (name shed) (type room))
  (domain-fact (name at) (param-values r1 hall))
  (domain-fact (name connected) (param-values lab hall))
  (domain-fact (name connected) (param-values hall shed))
  (domain-fact (name blocked) (param-values shed))
  (goal-class (class GOTO) (param-names robot from to) (param-types robot room room))
  (domain-operator (name move) (param-names robot from to))
  (domain-effect (name move-leaves) (part-of move) (predicate at) (param-names robot from)
                 (type NEGATIVE))
  (domain-effect (name move-arrives) (part-of move) (predicate at) (param-names robot to)))
(deffunction move-precondition (?root)
  (bind ?f (sym-cat ?root -and))
  (assert (pddl-formula (id ?f) (part-of ?root) (type conjunction)))
  (assert (pddl-predicate (id (sym-cat ?f -at)) (part-of ?f) (predicate at)
                          (param-names robot from)))
  (assert (pddl-formula (id (sym-cat ?f -or)) (part-of ?f) (type disjunction)))
  (assert (pddl-predicate (id (sym-cat ?f -or-1)) (part-of (sym-cat ?f -or)) (predicate connected)
                          (param-names from to)))
  (assert (pddl-predicate (id (sym-cat ?f -or-2)) (part-of (sym-cat ?f -or)) (predicate connected)
                          (param-names to from)))
  (assert (pddl-formula (id (sym-cat ?f -not)) (part-of ?f) (type negation)))
  (assert (pddl-predicate (id (sym-cat ?f -not-blocked)) (part-of (sym-cat ?f -not))
                          (predicate blocked) (param-names to))))
(defrule setup
  (not (setup-done))
  =>
  (assert (setup-done))
  (move-precondition GOTO)
  (move-precondition move)
  (assert (goal (id TO-LAB) (class GOTO) (mode FORMULATED) (params robot r1 from hall to lab)))
  (assert (goal (id TO-SHED) (class GOTO) (mode FORMULATED) (params robot r1 from hall to shed)))
  (assert (goal (id BACK) (class GOTO) (mode FORMULATED) (params robot r1 from lab to hall))))
(defrule expand-goto
  ?g <- (goal (id ?id) (class GOTO) (mode SELECTED) (params robot ?r from ?from to ?to))
  =>
  (assert (plan (id (sym-cat ?id -PLAN)) (goal-id ?id)))
  (assert (plan-action (id 1) (goal-id ?id) (plan-id (sym-cat ?id -PLAN)) (action-name move)
                       (param-names robot from to) (param-values ?r ?from ?to) (duration 3)))
  (modify ?g (mode EXPANDED)))
(defrule show-executable
  (declare (salience -400))
  (goal (id ?id) (mode FORMULATED) (is-executable ?e))
  =>
  (printout t "t=" (clock-now) " " ?id " executable " ?e crlf))
(defrule unblock-shed-when-back
  (goal (id BACK) (mode EVALUATED) (outcome COMPLETED))
  ?b <- (domain-fact (name blocked) (param-values shed))
  =>
  (printout t "the shed opens" crlf)
  (retract ?b))
(defrule world
  (declare (salience -9999))
  (setup-done)
  (not (world-shown))
  (not (goal))
  =>
  (assert (world-shown))
  (do-for-all-facts ((?f domain-fact)) TRUE (printout t "  " ?f:name " " (implode$ ?f:param-values) crlf)))
(reset)
(run)
(printout t "objects of type room: " (domain-objects-of-type room) crlf)
