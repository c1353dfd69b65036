(deffacts d3
  (a 1)
  (b (+ 1 (nofn))))
