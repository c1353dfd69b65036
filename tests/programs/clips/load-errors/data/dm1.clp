(defmodule A "doc" (export ?ALL) (import))
