(deftemplate foo (slot a (bogus 1)))
