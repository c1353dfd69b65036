(deftemplate foo "a comment"
  (slot a (type INTEGER) (default 3))
  (multislot b (allowed-values x y z) (range 1 2)) (slot c (default (+ 1 2)) (type BAR)))
