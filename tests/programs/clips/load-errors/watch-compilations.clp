; (watch compilations): load names each construct as it is read, and shows for each rule
; which joins it makes (+j) and which it shares (=j), one line per disjunct.
(watch compilations)
(load "data/compilations.clp")
(unwatch compilations)
(clear)
(load "data/compilations.clp")
