; hello.clp: a first CLIPS program for clipsx (and for CLIPS 6.4: the output is the same).
; Run it with:  clipsx -f2 examples/hello.clp

(deftemplate greeting "Who to greet, and how."
  (slot name (type STRING))
  (slot times (type INTEGER) (range 1 10) (default 1)))

(deffunction greet (?name ?times)
  (loop-for-count (?i 1 ?times)
    (printout t "Hello, " ?name "! (" ?i "/" ?times ")" crlf)))

(deffunction mod-of (?a ?b) (- ?a (* ?b (div ?a ?b))))

(deffunction primes-below (?n)
  (bind ?found (create$))
  (loop-for-count (?candidate 2 (- ?n 1))
    (bind ?prime TRUE)
    (foreach ?p ?found
      (if (= (mod-of ?candidate ?p) 0) then (bind ?prime FALSE) (break)))
    (if ?prime then (bind ?found (create$ ?found ?candidate))))
  ?found)

(deffunction factorial (?n)
  (if (<= ?n 1) then 1 else (* ?n (factorial (- ?n 1)))))

(defglobal ?*audience* = "rules engine")

(greet ?*audience* 2)
(printout t "Primes below 30: " (primes-below 30) crlf)
(printout t "20! = " (factorial 20) crlf)
(printout t "1/3 = " (/ 1 3) ", 2^0.5 ~ " (* 1.41421356237 1.0) crlf)
(ppdeftemplate greeting)
(exit)
