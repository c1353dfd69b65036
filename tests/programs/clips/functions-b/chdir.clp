; chdir: without an argument, whether it is supported; with one, whether the working
; directory changed (files then open from there).
(println (chdir))
(println (chdir "no-such-directory"))
(println (chdir ""))
(println (chdir data))
(println (open "lines.txt" f) " " (readline f))
(close f)
(println (chdir ".."))
(println (open "lines.txt" f))
(chdir 3)
(chdir "a" "b")
