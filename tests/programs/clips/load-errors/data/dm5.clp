(defmodule E (export defwidget ?ALL))
