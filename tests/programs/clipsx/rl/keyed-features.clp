; Numeric features keyed to one fact of a template (key-slot, key): one per order, named
; as declared; a key-slot the template lacks is refused with what is wrong.
(require goal-reasoning)
(deftemplate order (slot id) (slot deadline))
(deffacts d
  (domain-object (name r1) (type robot))
  (goal-class (class GOTO) (param-names r) (param-types robot))
  (order (id O1) (deadline 300))
  (order (id O2) (deadline 900))
  (rl-numeric-feature (name deadline-O2) (template order) (slot deadline)
                      (key-slot id) (key O2) (max 1200))
  (rl-numeric-feature (name deadline-O3) (template order) (slot deadline)
                      (key-slot id) (key O3) (max 1200)))
(reset)
(rl-spaces)
(reset)
(assert (rl-numeric-feature (name bad) (template order) (slot deadline) (key-slot name) (key O1)))
(rl-spaces)
