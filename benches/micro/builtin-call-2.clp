;;; builtin-call-2.clp -- builtin-call.clp with the call made twice per turn.
(deffunction spin (?n) (loop-for-count (?i 1 ?n) do (eq ?i 1) (eq ?i 1)))
(spin 100000)
(exit)
