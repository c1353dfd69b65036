(deffunction f8 (?a) (while TRUE do (if ?a then (return (+ 1 (break)))))))
