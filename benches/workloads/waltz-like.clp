;;; waltz-like.clp -- Waltz-style line-labelling benchmark.
;;;
;;; The scene is a row of ?*cubes* line drawings of a cube, each seen with its top
;;; face visible: an outline hexagon (six lines) plus three inner lines that meet
;;; at a fork. Every line may be labelled convex (plus), concave (minus) or an
;;; occluding boundary in either direction (fwd: the arrow runs from the line's
;;; `from` point to its `to` point, with the object on the right; back: the
;;; opposite). Every junction (L, arrow or fork) allows only the labellings in a
;;; small catalogue, written in the junction's own terms (in/out for boundary
;;; arrows pointing into or out of the junction, edges in counter-clockwise order).
;;;
;;; Rules expand the catalogue into candidate labellings per junction, then prune
;;; to arc consistency (Waltz filtering): a line label dies when some junction at
;;; an end of the line has no candidate giving the line that label, and a junction
;;; candidate dies when it gives a line a label that line no longer has. Some cubes
;;; get a seed label on one line, so propagation differs from cube to cube. The
;;; arc-consistent result does not depend on the order in which rules fire.

(defglobal ?*cubes* = 500)
(defglobal ?*unique* = 0)
(defglobal ?*empty* = 0)

(deftemplate line (slot id) (slot from) (slot to))
(deftemplate junction (slot id) (slot type) (slot at)
   (slot e1) (slot e2) (slot e3 (default none)))
(deftemplate combo (slot type) (slot a) (slot b) (slot c (default none)))
(deftemplate cand (slot j) (slot a) (slot b) (slot c (default none)))
(deftemplate lab (slot line) (slot label))
(deftemplate seed (slot line) (slot label))
(deftemplate phase (slot name))

(deffacts catalogue
   (phase (name build))
   ;; L: (first second) counter-clockwise across the convex angle
   (combo (type L) (a in) (b out))
   (combo (type L) (a out) (b in))
   (combo (type L) (a plus) (b out))
   (combo (type L) (a in) (b plus))
   (combo (type L) (a minus) (b in))
   (combo (type L) (a out) (b minus))
   ;; arrow: (barb shaft barb) counter-clockwise inside the wedge
   (combo (type arrow) (a in) (b plus) (c out))
   (combo (type arrow) (a plus) (b minus) (c plus))
   (combo (type arrow) (a minus) (b plus) (c minus))
   ;; fork: any rotation
   (combo (type fork) (a plus) (b plus) (c plus))
   (combo (type fork) (a minus) (b minus) (c minus))
   (combo (type fork) (a minus) (b out) (c in))
   (combo (type fork) (a in) (b minus) (c out))
   (combo (type fork) (a out) (b in) (c minus)))

;;; Point p of cube k is k*10+p: 0 centre, 1 top, 2 upper right, 3 lower right,
;;; 4 bottom, 5 lower left, 6 upper left. Line i of cube k is k*10+i.
(deffunction add-line (?k ?i ?from ?to)
   (assert (line (id (+ (* ?k 10) ?i)) (from (+ (* ?k 10) ?from)) (to (+ (* ?k 10) ?to)))))

(deffunction add-junction (?k ?p ?type ?a ?b ?c)
   (bind ?base (* ?k 10))
   (if (= ?c 0)
    then (assert (junction (id (+ ?base ?p)) (type ?type) (at (+ ?base ?p))
                           (e1 (+ ?base ?a)) (e2 (+ ?base ?b))))
    else (assert (junction (id (+ ?base ?p)) (type ?type) (at (+ ?base ?p))
                           (e1 (+ ?base ?a)) (e2 (+ ?base ?b)) (e3 (+ ?base ?c))))))

(deffunction add-cube (?k)
   ;; outline, clockwise: top, upper right, lower right, bottom, lower left, upper left
   (add-line ?k 1 1 2) (add-line ?k 2 2 3) (add-line ?k 3 3 4)
   (add-line ?k 4 4 5) (add-line ?k 5 5 6) (add-line ?k 6 6 1)
   ;; inner lines from the centre
   (add-line ?k 7 0 2) (add-line ?k 8 0 6) (add-line ?k 9 0 4)
   (add-junction ?k 0 fork 7 8 9)
   (add-junction ?k 2 arrow 1 7 2)
   (add-junction ?k 6 arrow 5 8 6)
   (add-junction ?k 4 arrow 3 9 4)
   (add-junction ?k 1 L 6 1 0)
   (add-junction ?k 3 L 2 3 0)
   (add-junction ?k 5 L 4 5 0)
   (bind ?kind (- ?k (* 5 (div ?k 5))))
   (if (= ?kind 1) then (assert (seed (line (+ (* ?k 10) 1)) (label fwd))))
   (if (= ?kind 2) then (assert (seed (line (+ (* ?k 10) 9)) (label minus))))
   (if (= ?kind 3) then (assert (seed (line (+ (* ?k 10) 4)) (label back))))
   (if (= ?kind 4) then (assert (seed (line (+ (* ?k 10) 7)) (label plus)))))

;;; A label local to junction point ?p, for a line starting at ?from, in line terms.
(deffunction globalize (?local ?from ?p)
   (if (eq ?local in)
    then (if (eq ?from ?p) then back else fwd)
    else (if (eq ?local out)
          then (if (eq ?from ?p) then fwd else back)
          else ?local)))

(defrule build-scene
   (declare (salience 100))
   ?f <- (phase (name build))
   =>
   (loop-for-count (?k 0 (- ?*cubes* 1)) do (add-cube ?k))
   (modify ?f (name label)))

(defrule all-labels
   (declare (salience 50))
   (phase (name label))
   (line (id ?e))
   (not (seed (line ?e)))
   =>
   (foreach ?l (create$ plus minus fwd back)
      (assert (lab (line ?e) (label ?l)))))

(defrule seeded-label
   (declare (salience 50))
   (phase (name label))
   (seed (line ?e) (label ?l))
   =>
   (assert (lab (line ?e) (label ?l))))

(defrule expand-two
   (declare (salience 50))
   (phase (name label))
   (junction (id ?j) (type ?t) (at ?p) (e1 ?x) (e2 ?y) (e3 none))
   (line (id ?x) (from ?fx))
   (line (id ?y) (from ?fy))
   (combo (type ?t) (a ?la) (b ?lb))
   =>
   (assert (cand (j ?j) (a (globalize ?la ?fx ?p)) (b (globalize ?lb ?fy ?p)))))

(defrule expand-three
   (declare (salience 50))
   (phase (name label))
   (junction (id ?j) (type ?t) (at ?p) (e1 ?x) (e2 ?y) (e3 ?z&~none))
   (line (id ?x) (from ?fx))
   (line (id ?y) (from ?fy))
   (line (id ?z) (from ?fz))
   (combo (type ?t) (a ?la) (b ?lb) (c ?lc))
   =>
   (assert (cand (j ?j) (a (globalize ?la ?fx ?p)) (b (globalize ?lb ?fy ?p))
                 (c (globalize ?lc ?fz ?p)))))

(defrule start-filtering
   (declare (salience 10))
   ?f <- (phase (name label))
   =>
   (modify ?f (name filter)))

;;; line labels without support at one of their junctions
(defrule drop-label-1
   (phase (name filter))
   ?f <- (lab (line ?e) (label ?l))
   (junction (id ?j) (e1 ?e))
   (not (cand (j ?j) (a ?l)))
   =>
   (retract ?f))

(defrule drop-label-2
   (phase (name filter))
   ?f <- (lab (line ?e) (label ?l))
   (junction (id ?j) (e2 ?e))
   (not (cand (j ?j) (b ?l)))
   =>
   (retract ?f))

(defrule drop-label-3
   (phase (name filter))
   ?f <- (lab (line ?e) (label ?l))
   (junction (id ?j) (e3 ?e&~none))
   (not (cand (j ?j) (c ?l)))
   =>
   (retract ?f))

;;; junction candidates that use a label their line no longer has
(defrule drop-cand-1
   (phase (name filter))
   ?c <- (cand (j ?j) (a ?l))
   (junction (id ?j) (e1 ?e))
   (not (lab (line ?e) (label ?l)))
   =>
   (retract ?c))

(defrule drop-cand-2
   (phase (name filter))
   ?c <- (cand (j ?j) (b ?l))
   (junction (id ?j) (e2 ?e))
   (not (lab (line ?e) (label ?l)))
   =>
   (retract ?c))

(defrule drop-cand-3
   (phase (name filter))
   ?c <- (cand (j ?j) (c ?l&~none))
   (junction (id ?j) (e3 ?e))
   (not (lab (line ?e) (label ?l)))
   =>
   (retract ?c))

(defrule start-counting
   (declare (salience -10))
   ?f <- (phase (name filter))
   =>
   (modify ?f (name count)))

(defrule unique-line
   (phase (name count))
   (lab (line ?e) (label ?l))
   (not (lab (line ?e) (label ~?l)))
   =>
   (bind ?*unique* (+ ?*unique* 1)))

(defrule empty-line
   (phase (name count))
   (line (id ?e))
   (not (lab (line ?e)))
   =>
   (bind ?*empty* (+ ?*empty* 1)))

(deffunction show-line (?e)
   (printout t "  line " ?e ":")
   (foreach ?l (create$ plus minus fwd back)
      (if (> (length$ (find-all-facts ((?f lab)) (and (= ?f:line ?e) (eq ?f:label ?l)))) 0)
       then (printout t " " ?l)))
   (printout t crlf))

(defrule report
   (declare (salience -10))
   ?f <- (phase (name count))
   =>
   (printout t "cubes: " ?*cubes* crlf)
   (printout t "lines: " (length$ (find-all-facts ((?x line)) TRUE)) crlf)
   (printout t "line labels left: " (length$ (find-all-facts ((?x lab)) TRUE)) crlf)
   (printout t "junction candidates left: " (length$ (find-all-facts ((?x cand)) TRUE)) crlf)
   (printout t "lines with one label: " ?*unique* crlf)
   (printout t "lines with no label: " ?*empty* crlf)
   (loop-for-count (?k 0 4) do
      (printout t "cube " ?k ":" crlf)
      (loop-for-count (?i 1 9) do (show-line (+ (* ?k 10) ?i))))
   (modify ?f (name done)))

(reset)
(run)
(exit)
