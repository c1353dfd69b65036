(load "data/glob-marks.clp")
