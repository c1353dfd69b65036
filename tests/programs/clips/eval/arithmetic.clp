; Integer and float arithmetic, comparison, and CLIPS's number printing.
(printout t (+ 1 2) " " (+ 1 2.0) " " (- 10 4 3) " " (* 2 3 4) crlf)
(printout t (/ 4 2) " " (/ 1 3) " " (/ 10 4) " " (div 7 2) " " (div -7 2) crlf)
(printout t 1e20 " " 1.5e-7 " " 123456789.0 " " 0.1 " " 100.0 " " -0.0 crlf)
(printout t (= 1 1.0) (eq 1 1.0) (<> 1 2) (< 1 2 3) (< 1 3 2) (>= 3 3 1) (<= 1 1) crlf)
(printout t (+ 9223372036854775807 0) crlf)
(printout t (* 1.5 2) " " (- 0.5 0.25) " " (+ 0.1 0.2) crlf)
(printout t (> 2.5 2) (= 2.0 2) crlf)
