(defrule h5 (a) => (bind x 1))
