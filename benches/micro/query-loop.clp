;;; query-loop.clp -- a fact-set query's test on every fact it visits: 2,000 facts, 50
;;; queries, the test an `and` of two `eq`s on ?t:slot references (100,000 tests).
(deftemplate trail (slot plan-id) (slot guest) (slot seat))
(defglobal ?*c* = 0)
(deffunction fill (?n)
   (loop-for-count (?i 1 ?n) do
      (assert (trail (plan-id (div ?i 10)) (guest ?i) (seat (mod ?i 10))))))
(deffunction scan (?id)
   (loop-for-count (?k 1 50) do
      (do-for-all-facts ((?t trail)) (and (eq ?t:plan-id ?id) (eq ?t:seat ?k))
         (bind ?*c* (+ ?*c* 1)))))
(fill 2000)
(scan 7)
(printout t ?*c* crlf)
(exit)
