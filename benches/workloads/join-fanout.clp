;;; join-fanout.clp -- many facts, several multi-pattern joins on shared variables.
;;;
;;; About 20,000 facts are asserted by a loop: 12,000 employees, 8,000 tasks and a
;;; few departments and sites, with attributes spread by modular arithmetic. Five
;;; rules join them in different shapes (a chain through three templates, a
;;; self-join, a wide two-pattern join, a not and an exists); each firing only
;;; bumps a counter, so nearly all the time is spent matching.

(defglobal ?*employees* = 12000)
(defglobal ?*tasks* = 8000)
(defglobal ?*depts* = 60)
(defglobal ?*sites* = 8)
(defglobal ?*cities* = 40)
(defglobal ?*skills* = 11)

(defglobal ?*local* = 0)
(defglobal ?*mentor* = 0)
(defglobal ?*staffed* = 0)
(defglobal ?*idle-dept* = 0)
(defglobal ?*busy* = 0)

(deftemplate emp (slot id) (slot dept) (slot city) (slot level) (slot skill))
(deftemplate dept (slot id) (slot site))
(deftemplate site (slot id) (slot city))
(deftemplate task (slot id) (slot dept) (slot city) (slot skill))
(deftemplate phase (slot name))

(deffunction modulo (?a ?b) (- ?a (* ?b (div ?a ?b))))

(deffacts start (phase (name load)))

(defrule load-data
   (declare (salience 100))
   ?p <- (phase (name load))
   =>
   (loop-for-count (?s 0 (- ?*sites* 1)) do
      (assert (site (id ?s) (city (modulo (* ?s 5) ?*cities*)))))
   (loop-for-count (?d 0 (- ?*depts* 1)) do
      (assert (dept (id ?d) (site (modulo ?d ?*sites*)))))
   (loop-for-count (?i 0 (- ?*employees* 1)) do
      (assert (emp (id ?i) (dept (modulo ?i ?*depts*))
                   (city (modulo (* ?i 7) ?*cities*))
                   (level (modulo (div ?i 7) 5))
                   (skill (modulo (+ (* ?i 3) (div ?i ?*depts*)) ?*skills*)))))
   (loop-for-count (?t 0 (- ?*tasks* 1)) do
      (assert (task (id ?t) (dept (modulo (* ?t 13) ?*depts*))
                    (city (modulo (* ?t 3) ?*cities*))
                    (skill (modulo (+ ?t (div ?t 7)) ?*skills*)))))
   (modify ?p (name match)))

;;; employee works in the city of their department's site
(defrule local-worker
   (phase (name match))
   (emp (id ?e) (dept ?d) (city ?c))
   (dept (id ?d) (site ?s))
   (site (id ?s) (city ?c))
   =>
   (bind ?*local* (+ ?*local* 1)))

;;; senior and junior in the same department with the same skill
(defrule mentor-pair
   (phase (name match))
   (emp (id ?a) (dept ?d) (level 4) (skill ?k))
   (emp (id ?b&~?a) (dept ?d) (level 0) (skill ?k))
   =>
   (bind ?*mentor* (+ ?*mentor* 1)))

;;; a task and an experienced employee in its city with its skill
(defrule staff-task
   (phase (name match))
   (task (id ?t) (skill ?k) (city ?c))
   (emp (skill ?k) (city ?c) (level ?l&:(>= ?l 3)))
   =>
   (bind ?*staffed* (+ ?*staffed* 1)))

;;; departments with no basic task (skill 0-2) in the city of their site
(defrule idle-department
   (phase (name match))
   (dept (id ?d) (site ?s))
   (site (id ?s) (city ?c))
   (not (task (dept ?d) (city ?c) (skill ?k&:(< ?k 3))))
   =>
   (bind ?*idle-dept* (+ ?*idle-dept* 1)))

;;; employees for whom some task of their department in their city needs their skill
(defrule busy-employee
   (phase (name match))
   (emp (id ?e) (dept ?d) (city ?c) (skill ?k))
   (exists (task (dept ?d) (city ?c) (skill ?k)))
   =>
   (bind ?*busy* (+ ?*busy* 1)))

(defrule report
   (declare (salience -10))
   ?p <- (phase (name match))
   =>
   (printout t "facts: " (+ (length$ (find-all-facts ((?x emp)) TRUE))
                            (length$ (find-all-facts ((?x task)) TRUE))
                            (length$ (find-all-facts ((?x dept)) TRUE))
                            (length$ (find-all-facts ((?x site)) TRUE))) crlf)
   (printout t "local workers: " ?*local* crlf)
   (printout t "mentor pairs: " ?*mentor* crlf)
   (printout t "staffed task matches: " ?*staffed* crlf)
   (printout t "idle departments: " ?*idle-dept* crlf)
   (printout t "busy employees: " ?*busy* crlf)
   (modify ?p (name done)))

(reset)
(run)
(exit)
