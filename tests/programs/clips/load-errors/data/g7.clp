(deftemplate foo (slot)) junk (deftemplate c (slot y)) junk2
(deftemplate d (slot y))
