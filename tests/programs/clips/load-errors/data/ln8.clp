(deftemplate foo (slot a (type
  FOO))
)
