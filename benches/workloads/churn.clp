;;; churn.clp -- assert / retract / modify churn.
;;;
;;; A clock fact ticks ?*ticks* times. Every tick asserts a transfer between two of
;;; ?*accounts* accounts; the transfer rule modifies both accounts and retracts the
;;; transfer; an overdraft rule tops up any negative balance (another modify); every
;;; 250 ticks the clock is duplicated into a mark fact that a bookkeeping rule
;;; counts and retracts. Working memory stays small while tens of thousands of facts
;;; come and go, so the cost is the per-change work of the matcher and the agenda.

(defglobal ?*ticks* = 40000)
(defglobal ?*accounts* = 50)
(defglobal ?*applied* = 0)
(defglobal ?*skipped* = 0)
(defglobal ?*topups* = 0)
(defglobal ?*marks* = 0)

(deftemplate clock (slot kind) (slot n))
(deftemplate account (slot id) (slot balance) (slot moves (default 0)))
(deftemplate transfer (slot id) (slot from) (slot to) (slot amount))

(deffunction modulo (?a ?b) (- ?a (* ?b (div ?a ?b))))

(deffacts start (clock (kind live) (n 0)))

(defrule open-accounts
   (declare (salience 100))
   (clock (kind live) (n 0))
   (not (account))
   =>
   (loop-for-count (?i 0 (- ?*accounts* 1)) do
      (assert (account (id ?i) (balance (+ 20 (modulo (* ?i 17) 31)))))))

(defrule tick
   ?c <- (clock (kind live) (n ?n&:(< ?n ?*ticks*)))
   =>
   (assert (transfer (id ?n)
                     (from (modulo (* ?n 7) ?*accounts*))
                     (to (modulo (+ (* ?n 11) 2) ?*accounts*))
                     (amount (+ 1 (modulo (* ?n ?n) 41)))))
   (if (= (modulo ?n 250) 0)
    then (duplicate ?c (kind mark)))
   (modify ?c (n (+ ?n 1))))

(defrule self-transfer
   (declare (salience 20))
   ?t <- (transfer (from ?a) (to ?a))
   =>
   (bind ?*skipped* (+ ?*skipped* 1))
   (retract ?t))

(defrule apply-transfer
   (declare (salience 10))
   ?t <- (transfer (from ?a) (to ?b&~?a) (amount ?m))
   ?x <- (account (id ?a) (balance ?ba) (moves ?ma))
   ?y <- (account (id ?b) (balance ?bb) (moves ?mb))
   =>
   (bind ?*applied* (+ ?*applied* 1))
   (modify ?x (balance (- ?ba ?m)) (moves (+ ?ma 1)))
   (modify ?y (balance (+ ?bb ?m)) (moves (+ ?mb 1)))
   (retract ?t))

(defrule overdraft
   (declare (salience 30))
   ?x <- (account (balance ?b&:(< ?b 0)))
   =>
   (bind ?*topups* (+ ?*topups* 1))
   (modify ?x (balance (+ ?b 40))))

(defrule count-mark
   (declare (salience 5))
   ?k <- (clock (kind mark) (n ?n))
   (not (transfer))
   =>
   (bind ?*marks* (+ ?*marks* 1))
   (retract ?k))

(defrule finish
   (declare (salience -10))
   (clock (kind live) (n ?n&:(>= ?n ?*ticks*)))
   =>
   (bind ?total 0)
   (bind ?moves 0)
   (do-for-all-facts ((?a account)) TRUE
      (bind ?total (+ ?total ?a:balance))
      (bind ?moves (+ ?moves ?a:moves)))
   (printout t "ticks: " ?n crlf)
   (printout t "transfers applied: " ?*applied* ", skipped: " ?*skipped* crlf)
   (printout t "top-ups: " ?*topups* ", marks: " ?*marks* crlf)
   (printout t "total balance: " ?total ", moves: " ?moves crlf)
   (printout t "facts left: " (length$ (find-all-facts ((?f transfer)) TRUE)) " transfers, "
               (length$ (find-all-facts ((?f clock)) TRUE)) " clocks" crlf)
   (printout t "balances:")
   (loop-for-count (?i 0 9) do
      (do-for-all-facts ((?a account)) (= ?a:id ?i) (printout t " " ?a:balance)))
   (printout t crlf))

(reset)
(run)
(exit)
