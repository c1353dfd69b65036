;;; execution.clp: the central agent's executability rules, the expansion of selected
;;; goals into robot plans (fixed sequences), and what happens when a goal finishes.
;;; Part of domains/rcll.clp.
;;;
;;; A goal is executable while (rcll-exec <id>) holds; each rule below derives it under
;;; logical support from the goal (FORMULATED) and the world facts, so it disappears as
;;; soon as a condition stops holding; two rules copy it into the goal's is-executable.
;;; Every robot goal needs an idle robot in the field (or one in WAIT-NOTHING-EXECUTABLE,
;;; which the goal interrupts); a station side a goal heads for is reserved (rcll-reserved)
;;; until the skill that uses it is done.

;;; Executability.

(defrule rcll-exec-enter-field
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (goal (id ?id) (class ENTER-FIELD) (mode FORMULATED) (params robot ?r $?))
    (rcll-robot (name ?r) (entered FALSE) (state IDLE))
    (not (rcll-robot (entered FALSE) (state BUSY))))
  =>
  (assert (rcll-exec ?id)))

(defrule rcll-exec-wait
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (exists (rcll-robot (state IDLE) (entered TRUE)))
    (goal (id ?id) (class WAIT-NOTHING-EXECUTABLE) (mode FORMULATED))
    (not (rcll-exec ~?id)))
  =>
  (assert (rcll-exec ?id)))

(defrule rcll-exec-buffer-cap
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (exists (rcll-robot (state IDLE|WAITING) (entered TRUE)))
    (goal (id ?id) (class BUFFER-CAP) (mode FORMULATED) (params target-mps ?cs $?))
    (rcll-machine (name ?cs) (state IDLE) (down FALSE) (cap nil))
    (not (rcll-reserved (machine ?cs) (side INPUT))))
  =>
  (assert (rcll-exec ?id)))

(defrule rcll-exec-discard
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (exists (rcll-robot (state IDLE|WAITING) (entered TRUE)))
    (goal (id ?id) (class DISCARD) (mode FORMULATED) (params wp-loc ?cs $?))
    (rcll-machine (name ?cs) (state PROCESSING|READY-AT-OUTPUT) (wp ?w))
    (rcll-wp (id ?w) (base CLEAR))
    (not (rcll-reserved (machine ?cs) (side OUTPUT))))
  =>
  (assert (rcll-exec ?id)))

(defrule rcll-exec-pay-with-base
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (exists (rcll-robot (state IDLE|WAITING) (entered TRUE)))
    (goal (id ?id) (class PAY-FOR-RINGS-WITH-BASE) (mode FORMULATED) (params wp-loc ?bs target-mps ?rs))
    (rcll-machine (name ?bs) (state IDLE))
    (not (rcll-reserved (machine ?bs)))
    (rcll-machine (name ?rs) (state ~BROKEN) (slide ?s)
                  (slide-pending ?p&:(< (+ ?s ?p) ?*RCLL-SLIDE-MAX*))))
  =>
  (assert (rcll-exec ?id)))

(defrule rcll-exec-pay-with-cap-carrier
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (exists (rcll-robot (state IDLE|WAITING) (entered TRUE)))
    (goal (id ?id) (class PAY-FOR-RINGS-WITH-CAP-CARRIER) (mode FORMULATED)
          (params wp-loc ?cs target-mps ?rs))
    (rcll-machine (name ?cs) (state PROCESSING|READY-AT-OUTPUT) (wp ?w))
    (rcll-wp (id ?w) (base CLEAR))
    (not (rcll-reserved (machine ?cs) (side OUTPUT)))
    (rcll-machine (name ?rs) (state ~BROKEN) (slide ?s)
                  (slide-pending ?p&:(< (+ ?s ?p) ?*RCLL-SLIDE-MAX*))))
  =>
  (assert (rcll-exec ?id)))

(defrule rcll-exec-pay-with-carrier-from-shelf
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (exists (rcll-robot (state IDLE|WAITING) (entered TRUE)))
    (goal (id ?id) (class PAY-FOR-RINGS-WITH-CARRIER-FROM-SHELF) (mode FORMULATED)
          (params wp-loc ?cs target-mps ?rs))
    (rcll-machine (name ?rs) (state ~BROKEN) (slide ?s)
                  (slide-pending ?p&:(< (+ ?s ?p) ?*RCLL-SLIDE-MAX*))))
  =>
  (assert (rcll-exec ?id)))

;; Production steps. A step is next when the order's step count says so; its workpiece
;; is a fresh base at the BS or is (or will be) at the output of the previous station.
;; MOUNT-RING keeps the two RSs from waiting for each other: a workpiece may not go to
;; an RS if, once it leaves it, it needs the other RS (param then: the next station that is
;; not this one) while a workpiece at (or heading for) that other RS needs this one.

(defrule rcll-exec-mount-ring-from-bs
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (exists (rcll-robot (state IDLE|WAITING) (entered TRUE)))
    (goal (id ?id) (class MOUNT-RING) (mode FORMULATED)
          (params order ?o ring-nr 1 ring-color ?col wp-loc C-BS target-mps ?rs then ?then $?))
    (rcll-order (id ?o) (step 0) (complexity ?c))
    (rcll-order-open ?o)
    (rcll-production (total ?total) (counts $?counts&:(rcll-may-start ?c ?total ?counts)))
    (rcll-machine (name C-BS) (state IDLE))
    (not (rcll-reserved (machine C-BS)))
    (rcll-ring-cost (color ?col) (cost ?cost))
    (rcll-machine (name ?rs) (state IDLE) (down FALSE) (slide ?sl&:(>= ?sl ?cost)))
    (not (rcll-reserved (machine ?rs) (side INPUT)))
    (not (rcll-wp (site ?then&~?rs) (then ?rs))))
  =>
  (assert (rcll-exec ?id)))

(defrule rcll-exec-mount-ring-from-rs
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (exists (rcll-robot (state IDLE|WAITING) (entered TRUE)))
    (goal (id ?id) (class MOUNT-RING) (mode FORMULATED)
          (params order ?o ring-nr ?k ring-color ?col wp-loc ?src&~C-BS target-mps ?rs&~?src
                  then ?then wp ?w))
    (rcll-order (id ?o) (step ?s&:(= ?s (- ?k 1))))
    (rcll-machine (name ?src) (state PROCESSING|READY-AT-OUTPUT) (wp ?w))
    (not (rcll-reserved (machine ?src) (side OUTPUT)))
    (rcll-ring-cost (color ?col) (cost ?cost))
    (rcll-machine (name ?rs) (state IDLE) (down FALSE) (slide ?sl&:(>= ?sl ?cost)))
    (not (rcll-reserved (machine ?rs) (side INPUT)))
    (not (rcll-wp (id ~?w) (site ?then&~?rs) (then ?rs))))
  =>
  (assert (rcll-exec ?id)))

(defrule rcll-exec-mount-ring-same-rs
  "The next ring is on the same RS: take the workpiece from its output to its input."
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (exists (rcll-robot (state IDLE|WAITING) (entered TRUE)))
    (goal (id ?id) (class MOUNT-RING) (mode FORMULATED)
          (params order ?o ring-nr ?k ring-color ?col wp-loc ?rs target-mps ?rs then ?then wp ?w))
    (rcll-order (id ?o) (step ?s&:(= ?s (- ?k 1))))
    (rcll-ring-cost (color ?col) (cost ?cost))
    (rcll-machine (name ?rs) (state READY-AT-OUTPUT) (wp ?w) (down FALSE)
                  (slide ?sl&:(>= ?sl ?cost)))
    (not (rcll-reserved (machine ?rs)))
    (not (rcll-wp (id ~?w) (site ?then&~?rs) (then ?rs))))
  =>
  (assert (rcll-exec ?id)))

(defrule rcll-exec-mount-cap-from-bs
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (exists (rcll-robot (state IDLE|WAITING) (entered TRUE)))
    (goal (id ?id) (class MOUNT-CAP) (mode FORMULATED) (params order ?o wp-loc C-BS target-mps ?cs $?))
    (rcll-order (id ?o) (step 0) (complexity ?c))
    (rcll-order-open ?o)
    (rcll-production (total ?total) (counts $?counts&:(rcll-may-start ?c ?total ?counts)))
    (rcll-machine (name C-BS) (state IDLE))
    (not (rcll-reserved (machine C-BS)))
    (rcll-machine (name ?cs) (state IDLE) (down FALSE) (cap ~nil))
    (not (rcll-reserved (machine ?cs) (side INPUT))))
  =>
  (assert (rcll-exec ?id)))

(defrule rcll-exec-mount-cap-from-rs
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (exists (rcll-robot (state IDLE|WAITING) (entered TRUE)))
    (goal (id ?id) (class MOUNT-CAP) (mode FORMULATED)
          (params order ?o wp-loc ?src&~C-BS target-mps ?cs cap-color ? wp ?w))
    (rcll-order (id ?o) (rings $?rings) (step ?s&:(= ?s (length$ ?rings))))
    (rcll-machine (name ?src) (state PROCESSING|READY-AT-OUTPUT) (wp ?w))
    (not (rcll-reserved (machine ?src) (side OUTPUT)))
    (rcll-machine (name ?cs) (state IDLE) (down FALSE) (cap ~nil))
    (not (rcll-reserved (machine ?cs) (side INPUT))))
  =>
  (assert (rcll-exec ?id)))

(defrule rcll-exec-deliver
  (declare (salience ?*RCLL-SAL-EXEC*))
  (logical
    (exists (rcll-robot (state IDLE|WAITING) (entered TRUE)))
    (goal (id ?id) (class DELIVER) (mode FORMULATED) (params order ?o wp-loc ?cs target-mps ?ds wp ?w))
    (rcll-order (id ?o) (rings $?rings) (step ?s&:(= ?s (+ 1 (length$ ?rings)))))
    (rcll-window-open ?o)
    (rcll-machine (name ?cs) (state PROCESSING|READY-AT-OUTPUT) (wp ?w))
    (not (rcll-reserved (machine ?cs) (side OUTPUT)))
    (rcll-machine (name ?ds) (state IDLE) (down FALSE))
    (not (rcll-reserved (machine ?ds) (side INPUT))))
  =>
  (assert (rcll-exec ?id)))

(defrule rcll-executable
  (declare (salience ?*RCLL-SAL-EXEC-SYNC*))
  ?g <- (goal (id ?id) (mode FORMULATED) (is-executable FALSE))
  (rcll-exec ?id)
  =>
  (modify ?g (is-executable TRUE)))

(defrule rcll-not-executable
  (declare (salience ?*RCLL-SAL-EXEC-SYNC*))
  ?g <- (goal (id ?id) (mode FORMULATED) (is-executable TRUE) (sub-type nil))
  (not (rcll-exec ?id))
  =>
  (modify ?g (is-executable FALSE)))

;;; Expansion: the robot nearest to where the goal starts, a fixed sequence of skills.

(deffunction rcll-interrupt-wait (?robot)
  "Ends the wait of a WAITING robot now (its WAIT-NOTHING-EXECUTABLE goal completes)."
  (do-for-fact ((?r rcll-robot)) (and (eq ?r:name ?robot) (eq ?r:state WAITING))
    (bind ?now (clock-now))
    (do-for-all-facts ((?a plan-action)) (and (eq ?a:goal-id ?r:goal) (eq ?a:state RUNNING))
      (modify ?a (end-time ?now)))))

(deffunction rcll-nearest-robot (?m ?side)
  "The idle robot nearest to ?m's ?side, or a waiting one (whose wait ends)."
  (bind ?p (rcll-point ?m ?side))
  (bind ?best FALSE)
  (bind ?best-d 0)
  (do-for-all-facts ((?r rcll-robot) (?at rcll-robot-pos))
    (and (or (eq ?r:state IDLE) (eq ?r:state WAITING)) (eq ?r:entered TRUE)
         (eq ?at:robot ?r:name))
    (bind ?d (rcll-travel-time ?at:x ?at:y (nth$ 1 ?p) (nth$ 2 ?p)))
    (if (or (not ?best) (< ?d ?best-d)) then (bind ?best ?r:name) (bind ?best-d ?d)))
  (if ?best then (rcll-interrupt-wait ?best))
  ?best)

(deffunction rcll-idle-robot ()
  (bind ?best FALSE)
  (do-for-fact ((?r rcll-robot)) (and (eq ?r:state IDLE) (eq ?r:entered TRUE))
    (bind ?best ?r:name))
  ?best)

(deffunction rcll-plan (?goal ?robot ?steps)
  "Asserts the plan of ?goal: ?steps are skills (name and arguments without the robot)
   separated by THEN; the robot becomes busy with the goal."
  (bind ?plan (sym-cat ?goal -PLAN))
  (bind ?waiting (eq (nth$ 1 ?steps) wait))
  (assert (plan (id ?plan) (goal-id ?goal)))
  (bind ?n 0)
  (while (> (length$ ?steps) 0)
    (bind ?end (member$ THEN ?steps))
    (bind ?step (if ?end then (subseq$ ?steps 1 (- ?end 1)) else ?steps))
    (bind ?steps (if ?end then (subseq$ ?steps (+ ?end 1) (length$ ?steps)) else (create$)))
    (bind ?n (+ ?n 1))
    (assert (plan-action (id ?n) (goal-id ?goal) (plan-id ?plan) (action-name (nth$ 1 ?step))
                         (param-values ?robot (rest$ ?step)) (precondition rcll))))
  (do-for-fact ((?r rcll-robot)) (eq ?r:name ?robot)
    (modify ?r (state (if ?waiting then WAITING else BUSY)) (goal ?goal))))

(deffunction rcll-reserve (?m ?side ?goal)
  (assert (rcll-reserved (machine ?m) (side ?side) (goal ?goal))))

(deffunction rcll-new-wp (?base ?site)
  (bind ?*RCLL-WP-SEQ* (+ ?*RCLL-WP-SEQ* 1))
  (bind ?id (sym-cat WP ?*RCLL-WP-SEQ*))
  (if (neq ?base nil) then (assert (rcll-wp (id ?id) (base ?base) (site ?site))))
  ?id)

(deffunction rcll-set-site (?w ?site ?then)
  (do-for-fact ((?f rcll-wp)) (eq ?f:id ?w) (modify ?f (site ?site) (then ?then))))

(deffunction rcll-slide-pending (?rs)
  (do-for-fact ((?s rcll-machine)) (eq ?s:name ?rs)
    (modify ?s (slide-pending (+ ?s:slide-pending 1)))))

(deffunction rcll-fetch-steps (?from ?w)
  "The skills that bring workpiece ?w into the robot's gripper: a base from the BS, or
   the workpiece at ?from's output."
  (if (eq ?from C-BS)
   then (create$ move C-BS OUTPUT THEN get-base C-BS ?w)
   else (create$ move ?from OUTPUT THEN wp-get ?from ?w)))

(deffunction rcll-start-product (?order ?w ?site ?then)
  "The order's workpiece: a base of its colour, from the BS."
  (do-for-fact ((?o rcll-order)) (eq ?o:id ?order)
    (assert (rcll-wp (id ?w) (base ?o:base) (order ?order) (site ?site) (then ?then)))))

(defrule rcll-expand-enter-field
  ?g <- (goal (id ?id) (class ENTER-FIELD) (mode SELECTED) (params robot ?r zone ?zone))
  =>
  (bind ?x (- (string-to-field (sub-string 4 4 ?zone)) 0.5))
  (bind ?y (- (string-to-field (sub-string 5 5 ?zone)) 0.5))
  (rcll-plan ?id ?r (create$ enter-field ?x ?y))
  (modify ?g (mode EXPANDED) (meta robot ?r)))

(defrule rcll-expand-wait
  ?g <- (goal (id ?id) (class WAIT-NOTHING-EXECUTABLE) (mode SELECTED))
  =>
  (bind ?r (rcll-idle-robot))
  (rcll-plan ?id ?r (create$ wait ?*RCLL-T-WAIT*))
  (modify ?g (mode EXPANDED) (meta robot ?r)))

(defrule rcll-expand-buffer-cap
  ?g <- (goal (id ?id) (class BUFFER-CAP) (mode SELECTED) (params target-mps ?cs $?))
  =>
  (bind ?r (rcll-nearest-robot ?cs INPUT))
  (bind ?w (rcll-new-wp nil nil))
  (rcll-reserve ?cs INPUT ?id)
  (rcll-plan ?id ?r (create$ move ?cs INPUT THEN get-shelf ?cs ?w THEN wp-put ?cs ?w RETRIEVE))
  (modify ?g (mode EXPANDED) (meta robot ?r)))

(defrule rcll-expand-discard
  ?g <- (goal (id ?id) (class DISCARD) (mode SELECTED) (params wp-loc ?cs $?))
  (rcll-machine (name ?cs) (wp ?w))
  =>
  (bind ?r (rcll-nearest-robot ?cs OUTPUT))
  (rcll-reserve ?cs OUTPUT ?id)
  (rcll-plan ?id ?r (create$ move ?cs OUTPUT THEN wp-get ?cs ?w THEN discard ?w))
  (modify ?g (mode EXPANDED) (meta robot ?r)))

(defrule rcll-expand-pay-with-base
  ?g <- (goal (id ?id) (class PAY-FOR-RINGS-WITH-BASE) (mode SELECTED) (params wp-loc ?bs target-mps ?rs))
  =>
  (bind ?r (rcll-nearest-robot ?bs OUTPUT))
  (bind ?w (rcll-new-wp RED ?rs))
  (rcll-reserve ?bs OUTPUT ?id)
  (rcll-slide-pending ?rs)
  (rcll-plan ?id ?r (create$ move ?bs OUTPUT THEN get-base ?bs ?w THEN move ?rs INPUT
                             THEN put-slide ?rs ?w))
  (modify ?g (mode EXPANDED) (meta robot ?r)))

(defrule rcll-expand-pay-with-cap-carrier
  ?g <- (goal (id ?id) (class PAY-FOR-RINGS-WITH-CAP-CARRIER) (mode SELECTED)
              (params wp-loc ?cs target-mps ?rs))
  (rcll-machine (name ?cs) (wp ?w))
  =>
  (bind ?r (rcll-nearest-robot ?cs OUTPUT))
  (rcll-reserve ?cs OUTPUT ?id)
  (rcll-slide-pending ?rs)
  (rcll-set-site ?w ?rs nil)
  (rcll-plan ?id ?r (create$ move ?cs OUTPUT THEN wp-get ?cs ?w THEN move ?rs INPUT
                             THEN put-slide ?rs ?w))
  (modify ?g (mode EXPANDED) (meta robot ?r)))

(defrule rcll-expand-pay-with-carrier-from-shelf
  ?g <- (goal (id ?id) (class PAY-FOR-RINGS-WITH-CARRIER-FROM-SHELF) (mode SELECTED)
              (params wp-loc ?cs target-mps ?rs))
  =>
  (bind ?r (rcll-nearest-robot ?cs INPUT))
  (bind ?w (rcll-new-wp nil nil))
  (rcll-slide-pending ?rs)
  (rcll-plan ?id ?r (create$ move ?cs INPUT THEN get-shelf ?cs ?w THEN move ?rs INPUT
                             THEN put-slide ?rs ?w))
  (modify ?g (mode EXPANDED) (meta robot ?r)))

(defrule rcll-expand-mount-ring
  ?g <- (goal (id ?id) (class MOUNT-RING) (mode SELECTED)
              (params order ?o ring-nr ?k ring-color ?col wp-loc ?from target-mps ?rs then ?then wp ?w))
  =>
  (bind ?r (rcll-nearest-robot ?from OUTPUT))
  (rcll-reserve ?from OUTPUT ?id)
  (rcll-reserve ?rs INPUT ?id)
  (if (eq ?from C-BS)
   then (rcll-start-product ?o ?w ?rs ?then)
        (rcll-order-started ?o)
   else (rcll-set-site ?w ?rs ?then))
  (rcll-plan ?id ?r (create$ (rcll-fetch-steps ?from ?w) THEN move ?rs INPUT THEN wp-put ?rs ?w ?col))
  (modify ?g (mode EXPANDED) (meta robot ?r)))

(defrule rcll-expand-mount-cap
  ?g <- (goal (id ?id) (class MOUNT-CAP) (mode SELECTED)
              (params order ?o wp-loc ?from target-mps ?cs cap-color ? wp ?w))
  =>
  (bind ?r (rcll-nearest-robot ?from OUTPUT))
  (rcll-reserve ?from OUTPUT ?id)
  (rcll-reserve ?cs INPUT ?id)
  (if (eq ?from C-BS)
   then (rcll-start-product ?o ?w ?cs C-DS)
        (rcll-order-started ?o)
   else (rcll-set-site ?w ?cs C-DS))
  (rcll-plan ?id ?r (create$ (rcll-fetch-steps ?from ?w) THEN move ?cs INPUT THEN wp-put ?cs ?w MOUNT))
  (modify ?g (mode EXPANDED) (meta robot ?r)))

(defrule rcll-expand-deliver
  ?g <- (goal (id ?id) (class DELIVER) (mode SELECTED) (params order ?o wp-loc ?cs target-mps ?ds wp ?w))
  =>
  (bind ?r (rcll-nearest-robot ?cs OUTPUT))
  (rcll-reserve ?cs OUTPUT ?id)
  (rcll-reserve ?ds INPUT ?id)
  (rcll-set-site ?w ?ds nil)
  (rcll-plan ?id ?r (create$ move ?cs OUTPUT THEN wp-get ?cs ?w THEN move ?ds INPUT
                             THEN wait-window ?o THEN wp-put ?ds ?w ?o))
  (modify ?g (mode EXPANDED) (meta robot ?r)))

;;; A finished goal frees its robot and reservations; a production step advances its
;;; order and drops the requests it no longer needs; a support goal serves a request.

(defrule rcll-goal-finished
  (declare (salience ?*RCLL-SAL-FINISHED*))
  (goal (id ?id) (class ?class) (mode FINISHED) (outcome ?out) (params $?params)
        (sub-type nil))
  =>
  (do-for-all-facts ((?r rcll-robot)) (eq ?r:goal ?id) (modify ?r (state IDLE) (goal nil)))
  (do-for-all-facts ((?l rcll-reserved)) (eq ?l:goal ?id) (retract ?l))
  (if (eq ?out COMPLETED) then
    (bind ?o (goal-param ?params order))
    (bind ?changed FALSE)
    (switch ?class
      (case MOUNT-RING then
        (bind ?changed (rcll-drop-requests ?o (goal-param ?params ring-nr))))
      (case MOUNT-CAP then
        (do-for-fact ((?f rcll-order)) (eq ?f:id ?o)
          (bind ?changed (rcll-drop-requests ?o (+ 1 (length$ ?f:rings))))))
      (case BUFFER-CAP then (bind ?changed (rcll-fulfil BUFFER (goal-param ?params target-mps))))
      (case DISCARD then (bind ?changed (rcll-fulfil DISCARD (goal-param ?params wp-loc))))
      (case PAY-FOR-RINGS-WITH-CAP-CARRIER then
        (bind ?changed (rcll-fulfil PAY (goal-param ?params target-mps)))
        (bind ?changed (or (rcll-fulfil DISCARD (goal-param ?params wp-loc)) ?changed)))
      (case PAY-FOR-RINGS-WITH-BASE then
        (bind ?changed (rcll-fulfil PAY (goal-param ?params target-mps))))
      (case PAY-FOR-RINGS-WITH-CARRIER-FROM-SHELF then
        (bind ?changed (rcll-fulfil PAY (goal-param ?params target-mps)))))
    (if (member$ ?class (create$ MOUNT-RING MOUNT-CAP DELIVER)) then
      (do-for-fact ((?f rcll-order)) (eq ?f:id ?o) (modify ?f (step (+ ?f:step 1)))))
    (if ?changed then (rcll-update-priorities))))
