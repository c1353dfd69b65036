; eval from a rule, deffunction or method: an unbound variable in its expression is [EVALUATN1], not the procedure's [PRCCODE5].
(defrule a ?f1 <- (fact 1) => (eval "(printout t ?f1 crlf)") (printout t done crlf))
(assert (fact 1))
(run)
(deffunction f () (eval "(+ ?x 1)"))
(f)
(defmethod g () (eval "?y"))
(g)
