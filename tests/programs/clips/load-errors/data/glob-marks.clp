; load progress marks of defglobals: one ':' for each variable name read
(defglobal ?*a* = 1 ?*b* = 2)
(defglobal ?bad = 1)
(defglobal nosuchmodule ?*c* = 1)
(defglobal ?*d*)
(defglobal ?*e* = 5 ?f)
(defglobal ?*g* = (create$ x y) ?*h* =)
(defglobal ?*i* = 3)
