(defrule r4 (a)
 (or (b) (and (c) (d)) (logical (e)))
 => (assert (x)) (while (> 1 2) do (printout t 1) (zzz)))
