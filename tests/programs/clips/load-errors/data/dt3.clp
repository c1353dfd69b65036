(deftemplate 3 (slot a))
