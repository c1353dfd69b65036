;;; rl.clp: what a domain exposes to reinforcement-learning goal selection.
;;;
;;; The engine (crate clipsx-rl) builds two spaces from facts, after (reset), fixed for
;;; the episode:
;;;   observation  one 0/1 feature per grounding of each domain-predicate over the
;;;                domain-objects of its param-types, named pred(v1#v2...) (pred() for no
;;;                parameters), predicates by name, groundings in the order of the sorted
;;;                objects; then the declared numeric features, in the order declared.
;;;   actions      one per goal class (sorted by name) and combination of values of its
;;;                identifying parameters (each over the sorted domain-objects of its type),
;;;                named Class#param#value#param#value in the goal-class's parameter order,
;;;                or Class alone when it has no identifying parameter.
;;; Nothing declared: every domain-predicate is observed and every goal-class is an action
;;; with all its parameters. A domain narrows or adds with the facts below. The spaces'
;;; schema hash (FNV-1a 64 of the feature and action names) ties a policy to them:
;;; clipsx spaces DOMAIN.clp prints it all.
;;;
;;; (rl-select-goal [candidates]) asks the active selector (a policy, random, the trainer)
;;; for one of the executable FORMULATED goals whose action is in the space, among the
;;; candidates (goal-select-rl gives the library's: root goals and the sub-goals of
;;; dispatched central trees; without: the root goals); (rl-reward N) adds
;;; to the current step's reward and the episode's score; (rl-episode-end) ends the
;;; episode (and halts the run); (rl-episode-end truncated): a limit cut it short.
;;; Part of the clipsx goal-reasoning library: load with (require goal-reasoning).

(deftemplate rl-predicate-feature
  "Observe only the predicates named by these facts (when there is none: every
   domain-predicate)."
  (slot predicate (type SYMBOL)))

(deftemplate rl-numeric-feature
  "A feature in [0, 1]: (value - min) / (max - min), clamped, of slot ?slot of the first
   fact of ?template (with key-slot: the first whose slot key-slot holds key, e.g. one
   order's deadline), or of global ?global (its name without the stars); 0 when absent or
   not a number."
  (slot name (type SYMBOL))
  (slot template (type SYMBOL) (default nil))
  (slot slot (type SYMBOL) (default nil))
  (slot key-slot (type SYMBOL) (default nil))
  (slot key (default nil))
  (slot global (type SYMBOL) (default nil))
  (slot min (type NUMBER) (default 0))
  (slot max (type NUMBER) (default 1)))

(deftemplate rl-action-class
  "Limits the actions to these goal classes (when there is none: every goal-class), each
   identified by the parameters param-names (ALL: every parameter of its goal-class; ()
   for none). distinct-values TRUE leaves out combinations that repeat a value."
  (slot class (type SYMBOL))
  (multislot param-names (type SYMBOL) (default ALL))
  (slot distinct-values (type SYMBOL) (allowed-symbols FALSE TRUE)))

(deffunction goal-select-rl (?candidates)
  "The reinforcement-learning selector: the active RL selector's choice among the
   candidates whose action is in the domain's action space (FALSE for none)."
  (rl-select-goal ?candidates))
