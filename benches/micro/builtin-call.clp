;;; builtin-call.clp -- one builtin call of two arguments, a variable and a constant,
;;; 100,000 times. Compare with builtin-call-2.clp, which makes the call twice per turn:
;;; the difference over 100,000 is the cost of one call.
(deffunction spin (?n) (loop-for-count (?i 1 ?n) do (eq ?i 1)))
(spin 100000)
(exit)
