(deftemplate tt (slot a))
(defmodule MAIN (export ?ALL))
(defmodule X "doc" (import MAIN deftemplate tt) (export deffunction f g) junk)
(defmodule Y (import MAIN ?ALL) (export ?NONE) (import MAIN deftemplate ?NONE) (export deftemplate a)(bogus))
