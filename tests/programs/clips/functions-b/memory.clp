; mem-used, mem-requests and release-mem answer numbers (what they count differs between
; CLIPS and clipsx, so only their relations are printed). That a clear and a release-mem
; bring mem-used back to where it was is checked by the suite's bigbug test.
(clear)
(release-mem)
(defglobal ?*used* = (mem-used) ?*requests* = (mem-requests))
(println (integerp ?*used*) " " (> ?*used* 0) " " (integerp ?*requests*) " " (> ?*requests* 0) " " (integerp (release-mem)))
(deftemplate point (slot x) (multislot tags))
(defrule double (point (x ?x)) => (assert (doubled (* 2 ?x))))
(deffunction f (?n) (+ ?n 1))
(loop-for-count (?i 1 200) (assert (point (x ?i) (tags a b c))))
(run)
(println (> (mem-used) ?*used*) " " (> (mem-requests) ?*requests*))
(mem-used 1)
(mem-requests 1)
(release-mem 1)
