(deftemplate t2 (slot a (default (nofn 1))))
