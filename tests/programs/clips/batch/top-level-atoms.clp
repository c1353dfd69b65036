; Atoms at top level: constants print nothing in batch*; unbound variables are errors.
foo
"a string"
3.50
[instance]
?x
$?y
?*undefined*
)
(printout t "after the stray paren" crlf)
(3 4)
("not a function")
(printout t "done" crlf)
