(deftemplate t10 (slot a (default ?NONE) (type INTEGER)) (slot b (default 1 2)))
