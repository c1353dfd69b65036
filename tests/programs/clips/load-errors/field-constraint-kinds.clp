; One field constraint cannot mix single-field terms with multifield ones ([PATTERN2]); a
; =(...) term is a multifield one when its function returns a multifield. A variable used
; as ?v and as $?v in the patterns is [ANALYSIS3]. Only a leading variable that stands
; alone or is followed by & binds the field; any other is a reference ([ANALYSIS4]).
(defrule m1 (data $?all&red) =>)
(defrule m2 (data ?one&=(create$ a)) =>)
(defrule m3 (data $?all&=(+ 1 2)) =>)
(defrule m4 (data =(rest$ (create$ a b))|blue) =>)
(defrule m5 (data $?all ?x|$?all) =>)
(defrule ok1 (data $?all&=(create$)) =>)
(defrule ok2 (data ?one&=(+ 1 2)) =>)
(defrule ok3 (data =(create$)|=(rest$ (create$ a))) =>)
(defrule s1 (data ?v $?v) =>)
(defrule s2 (data $?v) (other ?w&?v) =>)
(defrule s3 ?v <- (data) (other $?v) =>)
(defrule r1 (data ?a|?b) =>)
(defrule r2 (data ?a&?b) =>)
(defrule r3 (data red&?c) =>)
(defrule r4 (data ?a) (data ?d|?a) =>)
(defrule ok4 (data ?a&~red|?a&blue) =>)
(defrule ok5 (data ?a) (data green|?a) =>)
(list-defrules)
