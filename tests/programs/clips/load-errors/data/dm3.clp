(defmodule C (export deftemplate ?NONE x))
