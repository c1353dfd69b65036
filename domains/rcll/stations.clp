;;; stations.clp: the seven stations of the team and their state machines, the
;;; workpieces, downtimes and breakdowns. Part of domains/rcll.clp.
;;;
;;; A station is IDLE, PROCESSING a workpiece, READY-AT-OUTPUT until a robot takes it,
;;; WAIT-IDLE for 5 s, or BROKEN for 30 s; independently it can be DOWN (a scheduled
;;; downtime, slot down). The central agent prepares a station when a robot puts a
;;; workpiece on its input (prepare and instruction are folded into the put); the station
;;; then processes for its duration (from the referee box's mockup), shifted by a downtime
;;; that falls inside, and a prepare (put) waits while it is DOWN.
;;;   BS  dispenses a base (the robot's get-base skill waits for it)
;;;   CS  RETRIEVE: a cap carrier in, its cap buffered, the bare carrier out (+2 points);
;;;       MOUNT: the buffered cap onto the product. CS1 has GREY caps, CS2 BLACK.
;;;   RS  mounts a ring of one of its two colours (RS1 ORANGE GREEN, RS2 BLUE YELLOW),
;;;       consuming the ring's cost in bases from its slide (3 at most; a 4th breaks it)
;;;   DS  takes a product for an order; the delivery is scored when it is done
;;;   SS  holds its six stored C0 products; the agent does not use it (see README)

(defglobal
  ?*RCLL-T-BS* = 4.0             ; dispense 1.1 s + conveyor 2.7 s
  ?*RCLL-T-CS* = 21.7            ; conveyor 1.5 + cap 17.5 + conveyor 2.7
  ?*RCLL-T-RS* = 21.5            ; conveyor 1.5 + ring 17.3 + conveyor 2.7
  ?*RCLL-T-DS* = (create$ 3.746 4.746 3.983)  ; per gate
  ?*RCLL-T-WAIT-IDLE* = 5.0
  ?*RCLL-T-BROKEN* = 30.0
  ?*RCLL-SLIDE-MAX* = 3)

(deftemplate rcll-machine
  (slot name (type SYMBOL))
  (slot type (type SYMBOL) (allowed-values BS CS RS DS SS))
  (slot state (type SYMBOL) (default IDLE)
        (allowed-values IDLE PROCESSING READY-AT-OUTPUT WAIT-IDLE BROKEN))
  (slot down (type SYMBOL) (default FALSE))
  (slot wp (type SYMBOL) (default nil))          ; the workpiece inside or at the output
  (slot op (default nil))                        ; what it does: RETRIEVE, MOUNT, a colour, an order
  (slot busy-until (type NUMBER) (default 0.0))
  (slot in-x (type NUMBER)) (slot in-y (type NUMBER))   ; approach points
  (slot out-x (type NUMBER)) (slot out-y (type NUMBER))
  (slot cap-color (type SYMBOL) (default nil))   ; CS: its caps
  (slot cap (type SYMBOL) (default nil))         ; CS: the buffered cap
  (multislot ring-colors (type SYMBOL))          ; RS
  (slot slide (type INTEGER) (default 0))        ; RS: bases on the slide
  (slot slide-pending (type INTEGER) (default 0)) ; RS: bases on their way (agent bookkeeping)
  (slot shelf (type INTEGER) (default 3)))       ; CS: cap carriers on the shelf

(deftemplate rcll-wp
  "A workpiece: base colour (CLEAR for a cap carrier), rings, cap. site is the station it
   is at or being carried to, then the station it needs next (the agent's deadlock check)."
  (slot id (type SYMBOL))
  (slot base (type SYMBOL))
  (multislot rings (type SYMBOL))
  (slot cap (type SYMBOL) (default nil))
  (slot order (type SYMBOL) (default nil))
  (slot site (type SYMBOL) (default nil))
  (slot then (type SYMBOL) (default nil)))

(deftemplate rcll-reserved
  "A station side a robot's goal is heading for (the agent's bookkeeping, released by the
   skill that uses it)."
  (slot machine (type SYMBOL))
  (slot side (type SYMBOL) (allowed-values INPUT OUTPUT))
  (slot goal (type SYMBOL)))

(deffunction rcll-machine-type (?name)
  (switch ?name
    (case C-BS then BS) (case C-CS1 then CS) (case C-CS2 then CS) (case C-RS1 then RS)
    (case C-RS2 then RS) (case C-DS then DS) (default SS)))

;;; The stations stand where the layout puts them.

(defrule rcll-station-from-layout
  (declare (salience ?*RCLL-SAL-GAME*))
  (rcll-game (state PRODUCTION))
  (rcll-layout (machine ?m) (x ?x) (y ?y) (rotation ?rot))
  (not (rcll-machine (name ?m)))
  =>
  (bind ?a (* ?rot 0.0174532925))
  (bind ?dx (* 0.8 (cos ?a)))
  (bind ?dy (* 0.8 (sin ?a)))
  (assert (rcll-machine (name ?m) (type (rcll-machine-type ?m))
                        (in-x (+ ?x ?dx)) (in-y (+ ?y ?dy)) (out-x (- ?x ?dx)) (out-y (- ?y ?dy))
                        (cap-color (switch ?m (case C-CS1 then GREY) (case C-CS2 then BLACK)
                                              (default nil)))
                        (ring-colors (switch ?m (case C-RS1 then (create$ ORANGE GREEN))
                                                (case C-RS2 then (create$ BLUE YELLOW))
                                                (default (create$)))))))

(deffunction rcll-down-until (?m ?t)
  "The end of ?m's downtime if it is down at ?t, else ?t."
  (bind ?r ?t)
  (do-for-all-facts ((?d rcll-downtime)) (and (eq ?d:machine ?m) (<= ?d:from ?t) (> ?d:until ?t))
    (bind ?r ?d:until))
  ?r)

;;; Downtimes.

(defrule rcll-downtime-events
  (declare (salience ?*RCLL-SAL-GAME*))
  (rcll-game (state PRODUCTION))
  (rcll-downtime (machine ?m) (from ?f) (until ?u))
  =>
  (rcll-timer ?f down ?m)
  (rcll-timer ?u up ?m))

(defrule rcll-station-goes-down
  (declare (salience ?*RCLL-SAL-STATION*))
  ?f <- (rcll-timer-fired (kind down) (what ?m))
  =>
  (retract ?f)
  (do-for-fact ((?s rcll-machine)) (eq ?s:name ?m)
    (rcll-log ?m " DOWN until " (rcll-down-until ?m (clock-now)))
    (modify ?s (down TRUE))))

(defrule rcll-station-comes-up
  (declare (salience ?*RCLL-SAL-STATION*))
  ?f <- (rcll-timer-fired (kind up) (what ?m))
  =>
  (retract ?f)
  (do-for-fact ((?s rcll-machine)) (eq ?s:name ?m)
    (rcll-log ?m " up again")
    (modify ?s (down FALSE))))

(deffunction rcll-processing-end (?m ?start ?duration)
  "When processing that starts at ?start ends: shifted by a downtime that begins inside."
  (bind ?start (rcll-down-until ?m ?start))
  (bind ?end (+ ?start ?duration))
  (do-for-all-facts ((?d rcll-downtime))
    (and (eq ?d:machine ?m) (>= ?d:from ?start) (< ?d:from ?end))
    (bind ?end (+ ?end (- ?d:until ?d:from))))
  ?end)

;;; Processing.

(deffunction rcll-station-start (?name ?wp ?op)
  "A workpiece was put on ?name's input (prepared for ?op): processing starts."
  (do-for-fact ((?s rcll-machine)) (eq ?s:name ?name)
    (bind ?d (switch ?s:type
               (case CS then ?*RCLL-T-CS*) (case RS then ?*RCLL-T-RS*)
               (case DS then (bind ?gate 1)
                             (do-for-fact ((?o rcll-order)) (eq ?o:id ?op) (bind ?gate ?o:gate))
                             (nth$ ?gate ?*RCLL-T-DS*))
               (default ?*RCLL-T-BS*)))
    (bind ?end (rcll-processing-end ?name (clock-now) ?d))
    (clock-at ?end (sym-cat processed- ?name))
    (modify ?s (state PROCESSING) (wp ?wp) (op ?op) (busy-until ?end))))

(defrule rcll-station-processed
  (declare (salience ?*RCLL-SAL-STATION*))
  (clock (now ?now))
  ?s <- (rcll-machine (name ?m) (type ?type) (state PROCESSING) (busy-until ?t&:(<= ?t ?now))
                      (wp ?w) (op ?op) (cap ?cap) (slide ?slide))
  ?wp <- (rcll-wp (id ?w) (rings $?rings) (cap ?wcap))
  =>
  (switch ?type
    (case RS then
      (modify ?wp (rings ?rings ?op))
      (modify ?s (state READY-AT-OUTPUT) (slide (- ?slide (rcll-ring-cost-of ?op)))))
    (case CS then
      (if (eq ?op RETRIEVE)
       then (modify ?wp (cap nil))
            (rcll-award ?now 2 "retrieved cap" nil)
            (modify ?s (state READY-AT-OUTPUT) (cap ?wcap))
       else (modify ?wp (cap ?cap))
            (modify ?s (state READY-AT-OUTPUT) (cap nil))))
    (case DS then
      (assert (rcll-delivery (order ?op) (time ?now) (wp ?w)))
      (retract ?wp)
      (clock-at (+ ?now ?*RCLL-T-WAIT-IDLE*) (sym-cat idle- ?m))
      (modify ?s (state WAIT-IDLE) (wp nil) (op nil) (busy-until (+ ?now ?*RCLL-T-WAIT-IDLE*))))
    (default (modify ?s (state READY-AT-OUTPUT)))))

(deffunction rcll-station-taken (?name)
  "A robot took the workpiece from ?name's output."
  (do-for-fact ((?s rcll-machine)) (eq ?s:name ?name)
    (bind ?until (+ (clock-now) ?*RCLL-T-WAIT-IDLE*))
    (clock-at ?until (sym-cat idle- ?name))
    (modify ?s (state WAIT-IDLE) (wp nil) (op nil) (busy-until ?until))))

(defrule rcll-station-idle
  (declare (salience ?*RCLL-SAL-STATION*))
  (clock (now ?now))
  ?s <- (rcll-machine (state WAIT-IDLE|BROKEN) (busy-until ?t&:(<= ?t ?now)))
  =>
  (modify ?s (state IDLE)))

;;; Breakdowns: the station is BROKEN for 30 s; the points of unused slide bases and of a
;;; buffered cap are taken back, the slide and the buffer are emptied and a workpiece
;;; inside is lost. The agent avoids every cause; a 4th base on a slide is one.

(deffunction rcll-station-break (?name ?why)
  (do-for-fact ((?s rcll-machine)) (eq ?s:name ?name)
    (bind ?now (clock-now))
    (rcll-log ?name " BROKEN: " ?why)
    (if (> ?s:slide 0) then
      (rcll-award ?now (* -2 ?s:slide) "broken: bases taken back" nil))
    (if (neq ?s:cap nil) then (rcll-award ?now -2 "broken: cap taken back" nil))
    (if (neq ?s:wp nil) then
      (do-for-fact ((?w rcll-wp)) (eq ?w:id ?s:wp) (retract ?w)))
    (clock-at (+ ?now ?*RCLL-T-BROKEN*) (sym-cat repaired- ?name))
    (modify ?s (state BROKEN) (slide 0) (cap nil) (wp nil) (op nil)
               (busy-until (+ ?now ?*RCLL-T-BROKEN*)))))

(deffunction rcll-station-slide (?name)
  "A base was put on ?name's slide: +2 points, or BROKEN when the slide was full."
  (do-for-fact ((?s rcll-machine)) (eq ?s:name ?name)
    (if (>= ?s:slide ?*RCLL-SLIDE-MAX*)
     then (rcll-station-break ?name "a 4th base on the slide")
     else (rcll-award (clock-now) 2 "additional base" nil)
          (modify ?s (slide (+ ?s:slide 1))))))
