(deftemplate foo (slot a)
