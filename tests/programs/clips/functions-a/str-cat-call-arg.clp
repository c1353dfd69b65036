; A nested call whose result str-cat cannot take: CLIPS refuses it while reading.
(printout t (str-cat (create$ a b)) crlf)
(printout t (sym-cat x (create$)) crlf)
