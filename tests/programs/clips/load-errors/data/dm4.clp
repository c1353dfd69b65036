(defmodule D (import NOPE ?ALL))
