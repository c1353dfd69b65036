(deftemplate foo (slot a) (slot a))
