(defmodule B (export deftemplate foo bar) (bogus))
