(deftemplate foo (slot a [x]))
