;;; templates.clp: every template of the clipsx goal-reasoning library, read first so that
;;; the other files' rules and queries can name them. Part of (require goal-reasoning).

;;; Goals (goals.clp, goal-trees.clp)

(deftemplate goal
  (slot id (type SYMBOL))
  (slot class (type SYMBOL))
  (slot type (type SYMBOL) (allowed-values ACHIEVE MAINTAIN) (default ACHIEVE))
  (slot sub-type (type SYMBOL))
  (slot parent (type SYMBOL))
  (slot mode (type SYMBOL)
        (allowed-values FORMULATED SELECTED EXPANDED COMMITTED DISPATCHED FINISHED
                        EVALUATED RETRACTED))
  (slot outcome (type SYMBOL) (allowed-values UNKNOWN COMPLETED FAILED REJECTED))
  (multislot warning)
  (multislot error)
  (slot message (type STRING))
  (slot priority (type NUMBER) (default 0.0))
  (multislot params)
  (multislot meta)
  (multislot required-resources (type SYMBOL))
  (multislot acquired-resources (type SYMBOL))
  (slot committed-to (type SYMBOL))
  (slot verbosity (type SYMBOL) (allowed-values QUIET DEFAULT NOISY) (default DEFAULT))
  (slot is-executable (type SYMBOL) (allowed-values TRUE FALSE) (default FALSE)))

(deftemplate goal-class
  "A class of leaf goals: the parameters every goal of the class must give (by name, with
   their domain types), and optionally a precondition: the pddl-formula facts part-of the
   class name, grounded with the goal's parameters, decide is-executable."
  (slot class (type SYMBOL))
  (multislot param-names (type SYMBOL))
  (multislot param-types (type SYMBOL)))

(deftemplate goal-mode-seen
  "The last mode of a goal that the guard accepted."
  (slot id (type SYMBOL))
  (slot mode (type SYMBOL)))

(deftemplate resource-lock
  (slot resource (type SYMBOL))
  (slot owner (type SYMBOL)))

;;; Plans (plans.clp)

(deftemplate plan
  (slot id (type SYMBOL))
  (slot goal-id (type SYMBOL))
  (slot cost (type NUMBER) (default 0))
  (slot type (type SYMBOL) (allowed-values SEQUENTIAL) (default SEQUENTIAL)))

(deftemplate plan-action
  "One step of a plan; actions of a sequential plan run in id order."
  (slot id (type INTEGER))
  (slot goal-id (type SYMBOL))
  (slot plan-id (type SYMBOL))
  (slot action-name (type SYMBOL))
  (multislot param-names (type SYMBOL))
  (multislot param-values)
  (slot duration (type NUMBER) (default 1.0))
  (slot state (type SYMBOL) (default FORMULATED)
        (allowed-values FORMULATED PENDING RUNNING EXECUTION-SUCCEEDED EXECUTION-FAILED
                        FINAL FAILED))
  (slot executable (type SYMBOL) (allowed-values TRUE FALSE) (default FALSE))
  (slot precondition (type SYMBOL))
  (slot start-time (type NUMBER) (default 0.0))
  (slot end-time (type NUMBER) (default 0.0))
  (slot error-msg (type STRING)))

(deftemplate action-executor
  "How the actions called action-name run. By default an action is a simulated skill that
   takes its duration of clock time and succeeds with probability success-rate. With a
   function, the action runs by (funcall function <plan-action fact>) at once, and succeeds
   unless the function returns FALSE."
  (slot action-name (type SYMBOL))
  (slot function (type SYMBOL))
  (slot success-rate (type NUMBER) (range 0 1) (default 1.0)))

;;; The clock (clock.clp)

(deftemplate clock
  "The engine's clock. VIRTUAL time jumps to the next clock-event when nothing else is left
   to do, so simulated durations take no wall time; WALL time follows (time)."
  (slot now (type NUMBER) (default 0.0))
  (slot mode (type SYMBOL) (allowed-values VIRTUAL WALL) (default VIRTUAL))
  (slot started (type NUMBER) (default 0.0)))

(deftemplate clock-event
  "A time something waits for (an action's end, a timeout, the end of an episode)."
  (slot time (type NUMBER))
  (slot reason))

;;; The domain model (domain.clp)

(deftemplate domain-object-type
  (slot name (type SYMBOL))
  (slot super-type (type SYMBOL) (default object)))

(deftemplate domain-object
  (slot name (type SYMBOL))
  (slot type (type SYMBOL) (default object)))

(deftemplate domain-predicate
  (slot name (type SYMBOL))
  (multislot param-names (type SYMBOL))
  (multislot param-types (type SYMBOL)))

(deftemplate domain-fact
  "A true grounded predicate (closed world: absent means false)."
  (slot name (type SYMBOL))
  (multislot param-values))

(deftemplate domain-operator
  (slot name (type SYMBOL))
  (multislot param-names (type SYMBOL)))

(deftemplate domain-operator-parameter
  (slot operator (type SYMBOL))
  (slot name (type SYMBOL))
  (slot type (type SYMBOL) (default object)))

(deftemplate domain-effect
  "An effect of operator part-of: asserts (POSITIVE) or retracts (NEGATIVE) a domain-fact.
   Each argument is a parameter name, or the constant at the same position of
   param-constants when the name is c."
  (slot name (type SYMBOL))
  (slot part-of (type SYMBOL))
  (slot predicate (type SYMBOL))
  (multislot param-names (type SYMBOL))
  (multislot param-constants)
  (slot type (type SYMBOL) (allowed-values POSITIVE NEGATIVE) (default POSITIVE)))

(deftemplate pddl-formula
  "A node of a precondition: part-of an operator or goal class (the root), or of another
   formula."
  (slot id (type SYMBOL))
  (slot part-of (type SYMBOL))
  (slot type (type SYMBOL) (allowed-values conjunction disjunction negation atom)))

(deftemplate pddl-predicate
  "An atom of a precondition formula: predicate (or EQUALITY) over arguments given as in
   domain-effect."
  (slot id (type SYMBOL))
  (slot part-of (type SYMBOL))
  (slot predicate (type SYMBOL))
  (multislot param-names (type SYMBOL))
  (multislot param-constants))

(deftemplate pddl-grounding
  "Parameter values for evaluating the precondition rooted at root."
  (slot id (type SYMBOL))
  (slot root (type SYMBOL))
  (multislot param-names (type SYMBOL))
  (multislot param-values))

(deftemplate grounded-formula
  "A precondition node under one grounding: a formula (conjunction, disjunction, negation,
   atom) or a predicate with its resolved arguments."
  (slot id (type SYMBOL))
  (slot parent (type SYMBOL))
  (slot grounding (type SYMBOL))
  (slot type (type SYMBOL) (allowed-values conjunction disjunction negation atom predicate))
  (slot predicate (type SYMBOL))
  (multislot args)
  (slot is-satisfied (type SYMBOL) (allowed-values TRUE FALSE) (default FALSE)))

(deftemplate goal-grounding
  "The grounding that decides a goal's is-executable, from its class's precondition."
  (slot goal-id (type SYMBOL))
  (slot grounding (type SYMBOL)))
