; clipsx watches templates, rules and globals as a whole only: naming existing ones is [CLIPSX11].
(deftemplate t1)
(defrule r =>)
(defglobal ?*g* = 1)
(watch facts t1)
(watch rules r)
(unwatch activations r)
(watch globals g)
(list-watch-items facts)
