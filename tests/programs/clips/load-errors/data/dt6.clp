(deftemplate foo (slot a (default ?NONE) (default 3)))
