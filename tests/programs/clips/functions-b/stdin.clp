; Reading t / stdin: the golden harness gives an empty standard input, so every reader
; answers end of file (EOF, or -1 for get-char); the lines between are plain commands.
(println (read))
hello world
(println (readline))
(println (readline))
line two
(println (get-char) (get-char))
xy
(println (read t))
42
(println "done")
