(deftemplate t4 (slot a (type INTEGER SYMBOL ?VARIABLE)))
