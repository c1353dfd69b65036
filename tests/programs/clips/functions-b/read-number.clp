; read-number: a number, FALSE for another field, EOF at the end (and for a field cut by
; the end of the file). CLIPS 6.4 then reports ENVRNMNT8 (its read-number buffer is never
; freed), so this case is an expected failure.
(open "data/numbers.txt" n)
(println (read-number n))
(close n)
(open "data/short.txt" n)
(println (read-number n))
(close n)
