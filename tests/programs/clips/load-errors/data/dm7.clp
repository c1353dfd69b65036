(defmodule F::G)
