foo
foo bar baz
42 (nofn2)
42
"str"
?x
?*nog*
)
) foo
(3)
("x")
(foo)
(printout t (nofn))
[inst]
& | ~
(printout t "ok" crlf)
(printout t "unclosed"
(printout t "never" crlf)
