; A defmodule cannot be defined again once it exists (MAIN alone can).
(defmodule M (export ?ALL))
(defrule M::m1 (q) =>)
(defmodule M (export ?ALL))
(defmodule MAIN)
(defmodule N)
(defmodule N (export ?ALL))
