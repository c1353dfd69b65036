(deftemplate foo (slot a) (slot))
