;;; replay.clp: an option file for domains/rcll.clp: play the fixed game in
;;; domains/rcll/games/example.fct (written from --seed 42 with ?*RCLL-SAVE-GAME*) instead of
;;; drawing one; --seed then only varies the skill durations and the random selector.
;;;   clipsx run domains/rcll.clp domains/rcll/replay.clp --seed 1
;;; To write a game file: (defglobal ?*RCLL-SAVE-GAME* = "my-game.fct") in an option file.
(defglobal ?*RCLL-GAME-FILE* = "domains/rcll/games/example.fct")
