;;; bandit.clp: the smallest RL domain, for tests. One of two arms is hot (seeded); the
;;; observation shows which; pulling it scores 1, the other 0; one decision per episode.
(require goal-reasoning)

(defglobal ?*GOAL-SERIAL* = TRUE)

(deffacts bandit
  (domain-object-type (name arm))
  (domain-object (name left) (type arm))
  (domain-object (name right) (type arm))
  (domain-predicate (name hot) (param-names a) (param-types arm))
  (goal-class (class PULL) (param-names arm) (param-types arm))
  (bandit-setup))

(defrule bandit-start
  ?s <- (bandit-setup)
  =>
  (retract ?s)
  (bind ?hot (if (= (random 1 2) 1) then left else right))
  (assert (domain-fact (name hot) (param-values ?hot)))
  (assert (goal (id PULL-left) (class PULL) (mode FORMULATED) (is-executable TRUE)
                (params arm left)))
  (assert (goal (id PULL-right) (class PULL) (mode FORMULATED) (is-executable TRUE)
                (params arm right))))

(defrule bandit-pull
  ?g <- (goal (id ?id) (class PULL) (mode SELECTED) (params arm ?a))
  =>
  (if (any-factp ((?f domain-fact)) (and (eq ?f:name hot) (eq ?f:param-values (create$ ?a))))
   then (rl-reward 1))
  (modify ?g (mode FINISHED) (outcome COMPLETED))
  (rl-episode-end))
