(deftemplate t5 (slot a (allowed-symbols a b 3)))
