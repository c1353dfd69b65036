; RCLL scoring unit tests: deliveries asserted into the scoring rules of domains/rcll.clp
; (no game is played), checked against values worked out by hand from the rules tables
; (docs: shared reference rcll-cx.md 2.8). Ring costs: BLUE 0, GREEN 1, ORANGE 2, YELLOW 0.
; Pre-2023 table (2019):
;   D1  C0 in its window           cap 10 + delivery 20                          = 30
;   D2  C1 GREEN                    ring CC1 10 + pre-cap 10 + cap 10 + 20        = 50
;   D3  C2 BLUE ORANGE              5 + 20 + pre-cap 30 + 10 + 20                 = 85
;   D4  C3 BLUE GREEN ORANGE        5 + 10 + 20 + pre-cap 80 + 10 + 20            = 145
;   D5  C0 competitive              10 + 20 + competitive 10                      = 40
;   D6  C0 3.5 s late               10 + int(20 - 1.5 * 3) = 15                   = 25
;   D7  C0 12 s late                10 + 5                                        = 15
;   D8  C0 too early                10 + 0                                        = 10
;   D1 again (quantity 1 met)       wrong delivery                                = 1
;   delivery points at delta = 0 (on time), 1 .. 9 s late: 20, 18 17 15 14 12 11 9 8 6;
;   10 s and more: 5
; 2023 table:
;   C0 20, C1 30, C2 50, C3 100 for the delivery, no pre-cap: D1 30, D2 50, D3 85, D4 145;
;   late C0 with window length 120 (D9, [100, 220]): deduction trunc(f * 0.75 * 20) with
;   f = 0.25 / 0.5 / 0.75 / 1 for lateness up to 30 / 60 / 90 / beyond: 17 13 9 5 (+ cap 10);
;   a wrong delivery scores 0.
; Breakdown: an RS with 2 unused bases and a CS with a buffered cap break: -4 and -2; a 4th
; base on a full slide breaks the RS (its 3 bases: -6); the total is clamped at 0.
(load* "../../../../domains/rcll.clp")
(defglobal ?*RCLL-PLAY* = FALSE)
(deffacts scoring-game
  (rcll-ring-cost (color BLUE) (cost 0))
  (rcll-ring-cost (color GREEN) (cost 1))
  (rcll-ring-cost (color ORANGE) (cost 2))
  (rcll-ring-cost (color YELLOW) (cost 0))
  (rcll-order (id D1) (complexity C0) (base RED) (cap GREY) (start 0) (end 1200))
  (rcll-order (id D2) (complexity C1) (base RED) (rings GREEN) (cap GREY) (start 0) (end 1200))
  (rcll-order (id D3) (complexity C2) (base RED) (rings BLUE ORANGE) (cap GREY) (start 0) (end 1200))
  (rcll-order (id D4) (complexity C3) (base RED) (rings BLUE GREEN ORANGE) (cap GREY) (start 0) (end 1200))
  (rcll-order (id D5) (complexity C0) (base RED) (cap GREY) (start 0) (end 1200) (competitive TRUE))
  (rcll-order (id D6) (complexity C0) (base RED) (cap GREY) (start 100) (end 200))
  (rcll-order (id D7) (complexity C0) (base RED) (cap GREY) (start 100) (end 200))
  (rcll-order (id D8) (complexity C0) (base RED) (cap GREY) (start 100) (end 200))
  (rcll-order (id D9) (complexity C0) (base RED) (cap GREY) (start 100) (end 220)))
(deffunction deliver ($?pairs)
  "Asserts deliveries (order time ...) and runs the scoring rules."
  (while (> (length$ ?pairs) 0)
    (assert (rcll-delivery (order (nth$ 1 ?pairs)) (time (nth$ 2 ?pairs))))
    (bind ?pairs (rest$ (rest$ ?pairs))))
  (run))
(deffunction show ()
  (do-for-all-facts ((?d rcll-delivered)) TRUE
    (printout t ?d:order " at " ?d:time ": " ?d:points (if ?d:late then " late" else "") crlf))
  (do-for-all-facts ((?p rcll-points)) (eq ?p:order nil)
    (printout t "  " ?p:reason " " ?p:points crlf))
  (printout t "total " (rcll-total-points) crlf))

(printout t "== 2019" crlf)
(reset)
(deliver D1 50 D2 60 D3 70 D4 80 D5 90 D6 203.5 D7 212 D8 90 D1 100)
(show)
(printout t "delivery points, delta 0..11:")
(loop-for-count (?d 0 11) (printout t " " (rcll-delivery-points-2019 100 200 (+ 200 ?d))))
(printout t crlf)
(printout t "D4 ledger:")
(do-for-all-facts ((?p rcll-points)) (eq ?p:order D4) (printout t " " ?p:reason "=" ?p:points))
(printout t crlf)

(printout t "== 2023" crlf)
(reset)
(bind ?*RCLL-SCORING* 2023)
(deliver D1 50 D2 60 D3 70 D4 80 D1 100)
(show)
(printout t "late C0, window 100-220, late by 10 40 70 100:")
(foreach ?late (create$ 10 40 70 100)
  (printout t " " (rcll-delivery-points-2023 C0 100 220 (+ 220 ?late))))
(printout t crlf)
(deliver D9 290)
(show)

(printout t "== breakdown" crlf)
(reset)
(assert (rcll-machine (name C-RS1) (type RS) (slide 2)))
(assert (rcll-machine (name C-RS2) (type RS) (slide 3)))
(assert (rcll-machine (name C-CS1) (type CS) (cap GREY)))
(rcll-station-break C-RS1 "test")
(rcll-station-break C-CS1 "test")
(rcll-station-slide C-RS2)
(show)
(do-for-all-facts ((?m rcll-machine)) TRUE
  (printout t ?m:name " " ?m:state " slide " ?m:slide " cap " ?m:cap crlf))
