;;; rcll.clp: the RoboCup Logistics League (RCLL) production phase, played by a
;;; Carologistics-style central agent on the clipsx goal-reasoning library.
;;;
;;;   clipsx run domains/rcll.clp --selector central --seed 1
;;;
;;; One team (cyan) plays a 1200 s production phase: seven stations (BS, CS1, CS2, RS1, RS2,
;;; DS, SS), orders C0-C3 drawn as the referee box draws them, ring costs paid with extra
;;; bases, station downtimes and the scoring table. Robots (1-3) run skills with durations
;;; and travel times from a seeded field layout on the library's virtual clock, so a game
;;; takes milliseconds. At the end a report and one machine-readable line are printed:
;;;   [rcll] game over: points N deliveries D late L
;;; Options are defglobals below; override them by loading a file after this one, e.g.
;;;   clipsx run domains/rcll.clp domains/rcll/one-robot.clp --seed 3
;;; Everything is .clp; the parts live in domains/rcll/ (see domains/rcll/README.md).
;;; Run from the repository root (or from a folder where domains/rcll/ or
;;; ../../../../domains/rcll/ resolves, as the golden tests do).

(require goal-reasoning)

;;; Options.

(defglobal
  ?*RCLL-ROBOTS* = 3             ; 1-3 robots
  ?*RCLL-ROBOT-SPEED* = 1.0      ; 3.0 with one robot: the original work's setting
  ?*RCLL-SCORING* = 2019         ; 2019: the pre-2023 table (default); 2023: the 2023 table
  ?*RCLL-GAME-TIME* = 1200.0     ; the production phase, seconds of game time
  ?*RCLL-SKILL-NOISE* = 0.15     ; skill and travel durations vary uniformly by +-15 %
  ?*RCLL-GAME-FILE* = ""         ; load the game (orders, layout, ...) from this file
  ?*RCLL-SAVE-GAME* = ""         ; save the generated game to this file
  ?*RCLL-LOG* = TRUE             ; print game events ([rcll] lines)
  ?*RCLL-PLAY* = TRUE            ; FALSE: load only (the scoring unit tests)
  ?*GOAL-TRACE* = FALSE          ; the library's selection trace
  ?*GOAL-SERIAL* = FALSE)

;;; The parts, found relative to the working directory.

(deffunction rcll-find-dir ()
  (foreach ?dir (create$ "domains/rcll/" "../../../../domains/rcll/" "../domains/rcll/" "rcll/")
    (if (open (str-cat ?dir "game.clp") rcll-probe "r") then
      (close rcll-probe)
      (return ?dir)))
  (printout werror "[rcll] cannot find domains/rcll/: run from the repository root" crlf)
  "domains/rcll/")

(deffunction rcll-load-parts ()
  "Loads the parts once: (reset) evaluates this global's initial value again, and loading
   the parts again would undo what later files (option files) redefined."
  (bind ?dir (rcll-find-dir))
  (bind ?loaded (get-deffunction-list *))
  (if (not (or (member$ rcll-report ?loaded) (member$ MAIN::rcll-report ?loaded))) then
    (foreach ?part (create$ "game.clp" "stations.clp" "robots.clp" "agent.clp" "execution.clp" "rl.clp")
      (load* (str-cat ?dir ?part))))
  ?dir)

(defglobal ?*RCLL-DIR* = (rcll-load-parts))

(deffunction rcll-benchmark-seeds ()
  "The seeds of the 25 benchmark games (rcll/benchmark-seeds.txt): clipsx eval plays them
   when no --seed is given. Training never does (its seeds have bit 31 set)."
  (bind ?seeds (create$))
  (if (open (str-cat ?*RCLL-DIR* "benchmark-seeds.txt") rcll-seeds "r") then
    (bind ?line (readline rcll-seeds))
    (while (neq ?line EOF)
      (if (and (> (str-length ?line) 0) (neq (sub-string 1 1 ?line) "#")) then
        (bind ?seeds (create$ ?seeds (string-to-field ?line))))
      (bind ?line (readline rcll-seeds)))
    (close rcll-seeds))
  ?seeds)

(defglobal ?*BENCHMARK-SEEDS* = (rcll-benchmark-seeds))
