;;; game.clp: the RCLL game as the referee box runs it: templates, the seeded game
;;; (field layout, ring costs, orders, downtimes), game files, the scoring table, the end of
;;; the game and the report. Part of domains/rcll.clp.
;;;
;;; A game is the facts rcll-layout, rcll-ring-cost, rcll-order and rcll-downtime. They are
;;; drawn with (random) at the start of (run) (clipsx run --seed N seeds first), or read
;;; from ?*RCLL-GAME-FILE* with load-facts; ?*RCLL-SAVE-GAME* writes them with save-facts.

(defglobal
  ?*RCLL-SAL-GAME* = 9000        ; game set-up and the end of the game
  ?*RCLL-SAL-STATION* = 5000     ; station state machines (stations.clp)
  ?*RCLL-SAL-EFFECT* = 210       ; skill effects, above the library's plan rules (200)
  ?*RCLL-POINTS-SEQ* = 0
  ?*RCLL-DELIVER-AHEAD* = 60     ; the agent delivers at most this early (agent.clp)
  ?*RCLL-RING-COLORS* = (create$ BLUE GREEN ORANGE YELLOW)
  ?*RCLL-BASE-COLORS* = (create$ RED BLACK SILVER)
  ?*RCLL-CAP-COLORS* = (create$ BLACK GREY))

;;; Templates.

(deftemplate rcll-game
  (slot state (type SYMBOL) (allowed-values SETUP PRODUCTION POST-GAME) (default SETUP)))

(deftemplate rcll-layout
  "Where a station stands: zone centre (x, y) in metres and rotation in degrees."
  (slot machine (type SYMBOL))
  (slot zone (type SYMBOL))
  (slot x (type NUMBER))
  (slot y (type NUMBER))
  (slot rotation (type INTEGER)))

(deftemplate rcll-ring-cost
  (slot color (type SYMBOL))
  (slot cost (type INTEGER)))

(deftemplate rcll-order
  (slot id (type SYMBOL))
  (slot complexity (type SYMBOL) (allowed-values C0 C1 C2 C3))
  (slot base (type SYMBOL))
  (multislot rings (type SYMBOL))
  (slot cap (type SYMBOL))
  (slot gate (type INTEGER))
  (slot quantity (type INTEGER) (default 1))
  (slot start (type NUMBER))           ; the delivery window
  (slot end (type NUMBER))
  (slot activate-at (type NUMBER))
  (slot competitive (type SYMBOL) (default FALSE))
  (slot standing (type SYMBOL) (default FALSE))
  ;; progress (not part of a game file's meaning; saved at their defaults)
  (slot active (type SYMBOL) (default FALSE))
  (slot started (type SYMBOL) (default FALSE))
  (slot step (type INTEGER) (default 0))    ; production steps done: rings, cap
  (slot delivered (type INTEGER) (default 0)))

(deftemplate rcll-downtime
  (slot machine (type SYMBOL))
  (slot from (type NUMBER))
  (slot until (type NUMBER)))

(deftemplate rcll-points
  "The points ledger: one entry per scoring event."
  (slot id (type INTEGER))
  (slot time (type NUMBER))
  (slot points (type INTEGER))
  (slot reason (type STRING))
  (slot order (type SYMBOL) (default nil)))

(deftemplate rcll-delivery
  "A product left the DS: scored by rcll-score-delivery."
  (slot order (type SYMBOL))
  (slot time (type NUMBER))
  (slot wp (type SYMBOL)))

(deftemplate rcll-delivered
  "A scored delivery, for the report."
  (slot order (type SYMBOL))
  (slot time (type NUMBER))
  (slot late (type SYMBOL))
  (slot points (type INTEGER)))

(deffacts rcll-game (rcll-game))

;;; Helpers.

(deffunction rcll-log ($?items)
  (if ?*RCLL-LOG* then
    (printout t "[rcll] t=" (integer (clock-now)) " ")
    (foreach ?i ?items (printout t ?i))
    (printout t crlf)))

(deffunction rcll-uniform (?lo ?hi)
  "A number drawn uniformly from [?lo, ?hi]."
  (+ ?lo (* (- ?hi ?lo) (/ (random 0 100000) 100000.0))))

(deffunction rcll-pick (?items)
  (nth$ (random 1 (length$ ?items)) ?items))

(deffunction rcll-shuffle (?items)
  (bind ?out (create$))
  (while (> (length$ ?items) 0)
    (bind ?i (random 1 (length$ ?items)))
    (bind ?out (create$ ?out (nth$ ?i ?items)))
    (bind ?items (delete$ ?items ?i ?i)))
  ?out)

(deffunction rcll-ring-cost-of (?color)
  (bind ?c 0)
  (do-for-fact ((?r rcll-ring-cost)) (eq ?r:color ?color) (bind ?c ?r:cost))
  ?c)

(deffunction rcll-ahead-time (?c)
  "The agent starts an order at most this long before its delivery window (agent.clp)."
  (switch ?c (case C0 then 150) (case C1 then 250) (case C2 then 350) (default 450)))

(deffunction rcll-complexity-rings (?complexity)
  (switch ?complexity (case C0 then 0) (case C1 then 1) (case C2 then 2) (default 3)))

;;; The field layout: the seven stations in distinct, non-adjacent zones of the cyan half
;;; (7 x 8 zones of 1 m), away from the insertion area (zones x 5-7, y 1-2); the approach
;;; points (0.8 m in front of input and output) must lie inside the field.

(deffunction rcll-zone-ok (?x ?y ?rot ?taken)
  (if (and (>= ?x 5) (<= ?y 2)) then (return FALSE))
  (foreach ?t ?taken
    (bind ?tx (integer (/ ?t 10)))
    (bind ?ty (mod ?t 10))
    (if (and (<= (abs (- ?tx ?x)) 1) (<= (abs (- ?ty ?y)) 1)) then (return FALSE)))
  (bind ?a (* ?rot 0.0174532925))
  (bind ?dx (* 0.8 (cos ?a)))
  (bind ?dy (* 0.8 (sin ?a)))
  (bind ?cx (- ?x 0.5))
  (bind ?cy (- ?y 0.5))
  (foreach ?p (create$ (+ ?cx ?dx) (- ?cx ?dx))
    (if (or (< ?p 0.2) (> ?p 6.8)) then (return FALSE)))
  (foreach ?p (create$ (+ ?cy ?dy) (- ?cy ?dy))
    (if (or (< ?p 0.2) (> ?p 7.8)) then (return FALSE)))
  TRUE)

(deffunction rcll-generate-layout ()
  (bind ?taken (create$))
  (foreach ?m (create$ C-BS C-CS1 C-CS2 C-RS1 C-RS2 C-DS C-SS)
    (bind ?placed FALSE)
    (while (not ?placed)
      (bind ?x (random 1 7))
      (bind ?y (random 1 8))
      (bind ?rot (* 45 (random 0 7)))
      (if (rcll-zone-ok ?x ?y ?rot ?taken) then
        (bind ?placed TRUE)
        (bind ?taken (create$ ?taken (+ (* 10 ?x) ?y)))
        (assert (rcll-layout (machine ?m) (zone (sym-cat C-Z ?x ?y)) (x (- ?x 0.5))
                             (y (- ?y 0.5)) (rotation ?rot)))))))

;;; Ring costs: the colours shuffled; positions 2 and 4 cost 0, one of 1 and 3 costs 2,
;;; the other 1.

(deffunction rcll-generate-ring-costs ()
  (bind ?colors (rcll-shuffle ?*RCLL-RING-COLORS*))
  (bind ?two (if (= (random 1 2) 1) then 1 else 3))
  (loop-for-count (?i 1 4)
    (assert (rcll-ring-cost (color (nth$ ?i ?colors))
                            (cost (if (evenp ?i) then 0 else (if (= ?i ?two) then 2 else 1)))))))

;;; Orders, as game-randomize-orders: ten orders (the overtime order 11 is not played: one
;;; team never draws). Five pairs of complexities (one of C0/C1, one of C2/C3); orders 1
;;; and 2 are the standing orders (window [0, 1200]); orders 3-10 take the other eight in
;;; random order, the k-th with a delivery start around 180 + 120 k.

(deffunction rcll-order-rings (?n)
  (if (= ?n 0) then (return (create$)))
  (bind ?r1 (rcll-pick ?*RCLL-RING-COLORS*))
  (bind ?rings (create$ ?r1))
  (bind ?prev ?r1)
  (loop-for-count (?i 2 ?n)
    (bind ?r (rcll-pick (delete-member$ ?*RCLL-RING-COLORS* ?prev)))
    (bind ?rings (create$ ?rings ?r))
    (bind ?prev ?r))
  ?rings)

(deffunction rcll-draw-colors (?complexities)
  "Base, rings and cap per order, redrawn until consistent: a standing order's first ring
   costs 0, and no two ringed orders share (base, first ring). Returns base cap rings...
   END for each order."
  (bind ?ok FALSE)
  (while (not ?ok)
    (bind ?ok TRUE)
    (bind ?out (create$))
    (bind ?pairs (create$))
    (loop-for-count (?i 1 (length$ ?complexities))
      (bind ?n (rcll-complexity-rings (nth$ ?i ?complexities)))
      (bind ?base (rcll-pick ?*RCLL-BASE-COLORS*))
      (bind ?cap (rcll-pick ?*RCLL-CAP-COLORS*))
      (bind ?rings (rcll-order-rings ?n))
      (if (> ?n 0) then
        (bind ?pair (sym-cat ?base - (nth$ 1 ?rings)))
        (if (member$ ?pair ?pairs) then (bind ?ok FALSE))
        (bind ?pairs (create$ ?pairs ?pair))
        (if (and (<= ?i 2) (> (rcll-ring-cost-of (nth$ 1 ?rings)) 0)) then (bind ?ok FALSE)))
      (bind ?out (create$ ?out ?base ?cap ?rings END)))
    ) ; while
  ?out)

(deffunction rcll-window (?k ?complexity)
  "(start end activate-at) of the k-th (0-7) timed order."
  (bind ?start (+ 180 (* 120 ?k) (random -90 90)))
  (bind ?len (if (member$ ?complexity (create$ C0 C1)) then (random 90 180) else (random 150 210)))
  (bind ?lead (switch ?complexity
                (case C0 then (random 60 120)) (case C1 then (random 120 300))
                (case C2 then (random 300 400)) (default (random 400 500))))
  (bind ?act (max 0 (- ?start ?lead)))
  (if (< ?act 180) then (bind ?start (+ ?start (- 180 ?act))) (bind ?act 180))
  (if (> ?act 960) then (bind ?start (- ?start (- ?act 960))) (bind ?act 960))
  (bind ?end (+ ?start ?len))
  (if (> ?end 1200) then (bind ?start (- ?start (- ?end 1200))) (bind ?end 1200))
  (create$ ?start ?end (min ?act ?start)))

(deffunction rcll-generate-orders ()
  (bind ?pairs (create$))
  (loop-for-count (?i 1 5)
    (bind ?pairs (create$ ?pairs (rcll-pick (create$ C0 C1)) (rcll-pick (create$ C2 C3)))))
  (bind ?complexities (create$ (nth$ 1 ?pairs) (nth$ 2 ?pairs)
                               (rcll-shuffle (subseq$ ?pairs 3 10))))
  (bind ?competitive (random 3 10))
  (bind ?colors (rcll-draw-colors ?complexities))
  (loop-for-count (?i 1 10)
    (bind ?bar (member$ END ?colors))
    (bind ?spec (subseq$ ?colors 1 (- ?bar 1)))
    (bind ?colors (subseq$ ?colors (+ ?bar 1) (length$ ?colors)))
    (bind ?c (nth$ ?i ?complexities))
    (if (<= ?i 2)
     then (bind ?w (create$ 0 1200 0))
     else (bind ?w (rcll-window (- ?i 3) ?c)))
    (assert (rcll-order (id (sym-cat O ?i)) (complexity ?c) (base (nth$ 1 ?spec))
                        (cap (nth$ 2 ?spec)) (rings (subseq$ ?spec 3 (length$ ?spec)))
                        (gate (random 1 3)) (start (nth$ 1 ?w)) (end (nth$ 2 ?w))
                        (activate-at (nth$ 3 ?w)) (standing (if (<= ?i 2) then TRUE else FALSE))
                        (competitive (if (= ?i ?competitive) then TRUE else FALSE))))))

;;; Downtimes: one random RS and one random CS are DOWN for U[30, 60] s, starting
;;; U[180, 1200 - duration].

(deffunction rcll-generate-downtimes ()
  (foreach ?m (create$ (rcll-pick (create$ C-RS1 C-RS2)) (rcll-pick (create$ C-CS1 C-CS2)))
    (bind ?d (random 30 60))
    (bind ?from (random 180 (- 1200 ?d)))
    (assert (rcll-downtime (machine ?m) (from ?from) (until (+ ?from ?d))))))

;;; Timers: the game's far-future times (activations, produce-ahead times, downtimes, the
;;; end) wait as rcll-timer facts, and only the earliest is a clock-event at a time; when
;;; it is due, it becomes an rcll-timer-fired fact that the rules of its kind consume. (The
;;; library's clock joins every pending clock-event on each advance, and a rule joining the
;;; clock with all orders builds a token per order on each advance: both would cost more
;;; than the rest of the game's work.)

(deftemplate rcll-timer
  "A game time something waits for: kind (activate, ahead, deliver-ahead, close, down, up,
   game-over) and what it is about (an order, a station)."
  (slot time (type NUMBER))
  (slot kind (type SYMBOL))
  (slot what))

(deftemplate rcll-timer-armed
  (slot time (type NUMBER))
  (slot kind (type SYMBOL))
  (slot what))

(deftemplate rcll-timer-fired
  (slot kind (type SYMBOL))
  (slot what))

(deffunction rcll-timer (?time ?kind ?what)
  (assert (rcll-timer (time ?time) (kind ?kind) (what ?what))))

(defrule rcll-timer-arm
  "The earliest timer (the first asserted among equals) becomes the pending clock-event."
  (declare (salience ?*RCLL-SAL-GAME*))
  (not (rcll-timer-armed))
  (exists (rcll-timer))
  =>
  (bind ?first FALSE)
  (do-for-all-facts ((?t rcll-timer)) TRUE
    (if (or (not ?first) (< ?t:time (fact-slot-value ?first time))) then (bind ?first ?t)))
  (bind ?at (fact-slot-value ?first time))
  (bind ?k (fact-slot-value ?first kind))
  (bind ?w (fact-slot-value ?first what))
  (retract ?first)
  (assert (rcll-timer-armed (time ?at) (kind ?k) (what ?w)))
  (clock-at ?at (sym-cat ?k - ?w)))

(defrule rcll-timer-due
  (declare (salience ?*RCLL-SAL-GAME*))
  (clock (now ?now))
  ?a <- (rcll-timer-armed (time ?at&:(<= ?at ?now)) (kind ?k) (what ?w))
  =>
  (retract ?a)
  (assert (rcll-timer-fired (kind ?k) (what ?w))))

(defrule rcll-timer-game-over
  (declare (salience ?*RCLL-SAL-GAME*))
  ?f <- (rcll-timer-fired (kind game-over))
  =>
  (retract ?f))

;;; The start of the game: draw it (or load it), then production starts at t = 0.

(defrule rcll-game-setup
  (declare (salience ?*RCLL-SAL-GAME*))
  (test (eq ?*RCLL-PLAY* TRUE))
  ?g <- (rcll-game (state SETUP))
  =>
  (if (neq ?*RCLL-GAME-FILE* "")
   then (load-facts ?*RCLL-GAME-FILE*)
   else (rcll-generate-layout)
        (rcll-generate-ring-costs)
        (rcll-generate-orders)
        (rcll-generate-downtimes))
  (if (neq ?*RCLL-SAVE-GAME* "") then
    (save-facts ?*RCLL-SAVE-GAME* visible rcll-layout rcll-ring-cost rcll-order rcll-downtime))
  (modify ?g (state PRODUCTION))
  (rcll-timer ?*RCLL-GAME-TIME* game-over nil)
  (do-for-all-facts ((?o rcll-order)) TRUE
    (rcll-timer ?o:activate-at activate ?o:id)
    (rcll-timer (max 0 (- ?o:start ?*RCLL-DELIVER-AHEAD*)) deliver-ahead ?o:id)
    (rcll-timer (max 0 (- ?o:start (rcll-ahead-time ?o:complexity))) ahead ?o:id))
  (do-for-all-facts ((?o rcll-order)) TRUE
    (rcll-log "order " ?o:id " " ?o:complexity " " ?o:base " " (implode$ ?o:rings)
              (if (> (length$ ?o:rings) 0) then " " else "") ?o:cap " window " ?o:start "-" ?o:end
              " active " ?o:activate-at (if ?o:competitive then " competitive" else ""))))

;;; Orders become active at their activation time.

(defrule rcll-order-activate
  (declare (salience ?*RCLL-SAL-GAME*))
  ?f <- (rcll-timer-fired (kind activate) (what ?id))
  ?o <- (rcll-order (id ?id) (active FALSE))
  =>
  (retract ?f)
  (modify ?o (active TRUE))
  (assert (rcll-strategy-check)))


;;; Scoring. ?*RCLL-SCORING* 2019: the pre-2023 table (delivery in the window 20, late
;;; 20 - 1.5 floor(d) within 10 s, else 5; too early 0; pre-cap points). 2023: delivery
;;; 20/30/50/100 by complexity, minus trunc(f 0.75 P) when late, f = 1/4 per quarter of the
;;; window length; no pre-cap points. Both: rings 5/10/20 by cost, cap 10, competitive 10,
;;; additional bases and buffered caps 2 (stations.clp).

(deffunction rcll-ring-points (?cost)
  (nth$ (+ ?cost 1) (create$ 5 10 20)))

(deffunction rcll-precap-points (?complexity)
  (switch ?complexity (case C1 then 10) (case C2 then 30) (case C3 then 80) (default 0)))

(deffunction rcll-delivery-base-points (?complexity)
  (switch ?complexity (case C0 then 20) (case C1 then 30) (case C2 then 50) (default 100)))

(deffunction rcll-delivery-points-2019 (?start ?end ?t)
  (if (< ?t ?start) then (return 0))
  (if (<= ?t ?end) then (return 20))
  (bind ?late (- ?t ?end))
  (if (< ?late 10) then (return (integer (- 20 (* 1.5 (integer ?late))))))
  5)

(deffunction rcll-delivery-points-2023 (?complexity ?start ?end ?t)
  (bind ?p (rcll-delivery-base-points ?complexity))
  (if (<= ?t ?end) then (return ?p))
  (bind ?len (- ?end ?start))
  (bind ?late (- ?t ?end))
  (bind ?f (if (<= ?late (/ ?len 4)) then 0.25
            else (if (<= ?late (/ ?len 2)) then 0.5
            else (if (<= ?late (* 0.75 ?len)) then 0.75 else 1.0))))
  (- ?p (integer (* ?f 0.75 ?p))))

(deffunction rcll-award (?t ?points ?reason ?order)
  (if (<> ?points 0) then
    (rl-reward ?points)                 ; the RL reward: the points as the game awards them
    (bind ?*RCLL-POINTS-SEQ* (+ ?*RCLL-POINTS-SEQ* 1))
    (assert (rcll-points (id ?*RCLL-POINTS-SEQ*) (time ?t) (points ?points) (reason ?reason)
                         (order ?order))))
  ?points)

(deffunction rcll-score-wrong-delivery (?id ?t)
  (bind ?sum (rcll-award ?t (if (= ?*RCLL-SCORING* 2023) then 0 else 1) "wrong delivery" ?id))
  (assert (rcll-delivered (order ?id) (time ?t) (late FALSE) (points ?sum)))
  (rcll-log "delivered " ?id " again: " ?sum " points"))

(deffunction rcll-score-product (?id ?c ?rings ?s ?e ?comp ?t)
  (bind ?sum 0)
  (foreach ?r ?rings
    (bind ?cost (rcll-ring-cost-of ?r))
    (bind ?sum (+ ?sum (rcll-award ?t (rcll-ring-points ?cost) (str-cat "ring CC" ?cost) ?id))))
  (if (<> ?*RCLL-SCORING* 2023) then
    (bind ?sum (+ ?sum (rcll-award ?t (rcll-precap-points ?c) "pre-cap" ?id))))
  (bind ?sum (+ ?sum (rcll-award ?t 10 "cap" ?id)))
  (bind ?late (> ?t ?e))
  (bind ?sum (+ ?sum (rcll-award ?t (if (= ?*RCLL-SCORING* 2023)
                                     then (rcll-delivery-points-2023 ?c ?s ?e ?t)
                                     else (rcll-delivery-points-2019 ?s ?e ?t))
                                 (if ?late then "delivery late"
                                  else (if (< ?t ?s) then "delivery early" else "delivery"))
                                 ?id)))
  (if ?comp then (bind ?sum (+ ?sum (rcll-award ?t 10 "competitive" ?id))))
  (assert (rcll-delivered (order ?id) (time ?t) (late ?late) (points ?sum)))
  (rcll-log "delivered " ?id " " ?c (if ?late then " LATE" else "") ": " ?sum " points")
  ?sum)

(defrule rcll-score-delivery
  "A delivered product scores its production steps and the delivery (no workpiece
   tracking, as the referee box's default: every step is scored at delivery)."
  (declare (salience ?*RCLL-SAL-STATION*))
  ?d <- (rcll-delivery (order ?id) (time ?t))
  (not (rcll-delivery (time ?t2&:(< ?t2 ?t))))
  ?o <- (rcll-order (id ?id) (complexity ?c) (rings $?rings) (start ?s) (end ?e)
                    (quantity ?q) (delivered ?n) (competitive ?comp))
  =>
  (retract ?d)
  (modify ?o (delivered (+ ?n 1)))
  (bind ?sum 0)
  (if (>= ?n ?q)
   then (rcll-score-wrong-delivery ?id ?t)
   else (rcll-score-product ?id ?c ?rings ?s ?e ?comp ?t)))

;;; The end of the game and the report.

(deffunction rcll-total-points ()
  (bind ?sum 0)
  (do-for-all-facts ((?p rcll-points)) TRUE (bind ?sum (+ ?sum ?p:points)))
  (max 0 ?sum))

(deffunction rcll-report ()
  (printout t "[rcll] ---- game report ----" crlf)
  (printout t "[rcll] orders:" crlf)
  (do-for-all-facts ((?o rcll-order)) TRUE
    (bind ?when "not delivered")
    (do-for-fact ((?d rcll-delivered)) (eq ?d:order ?o:id)
      (bind ?when (str-cat "delivered at " (integer ?d:time) (if ?d:late then " (late)" else "")
                           ", " ?d:points " points")))
    (printout t "[rcll]   " ?o:id " " ?o:complexity " window " ?o:start "-" ?o:end
              (if ?o:competitive then " competitive" else "")
              (if ?o:started then " started" else "") ": " ?when crlf))
  (printout t "[rcll] points by reason:" crlf)
  (bind ?reasons (create$))
  (do-for-all-facts ((?p rcll-points)) TRUE
    (if (not (member$ ?p:reason ?reasons)) then (bind ?reasons (create$ ?reasons ?p:reason))))
  (foreach ?r ?reasons
    (bind ?sum 0)
    (bind ?n 0)
    (do-for-all-facts ((?p rcll-points)) (eq ?p:reason ?r)
      (bind ?sum (+ ?sum ?p:points))
      (bind ?n (+ ?n 1)))
    (printout t "[rcll]   " ?r ": " ?sum " (" ?n "x)" crlf))
  (bind ?deliveries 0)
  (bind ?late 0)
  (do-for-all-facts ((?d rcll-delivered)) TRUE
    (bind ?deliveries (+ ?deliveries 1))
    (if ?d:late then (bind ?late (+ ?late 1))))
  (printout t "[rcll] game over: points " (rcll-total-points) " deliveries " ?deliveries
            " late " ?late crlf))

(defrule rcll-game-over
  (declare (salience ?*RCLL-SAL-GAME*))
  ?g <- (rcll-game (state PRODUCTION))
  (clock (now ?now&:(>= ?now ?*RCLL-GAME-TIME*)))
  =>
  (modify ?g (state POST-GAME))
  (rcll-report)
  (rl-episode-end)                      ; the end of an RL episode; halts the run
  (halt))
