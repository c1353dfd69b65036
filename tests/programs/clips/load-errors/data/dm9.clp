(defmodule M1 "doc" (export deftemplate ?ALL) (import MAIN ?ALL))
