; Unsolvable: the same delivery, but the office closes at 8, and loading (1) plus the drive
; (6) plus the delivery (2) cannot end by then.
(define (problem deadline-too-tight)
  (:domain deadline)
  (:objects depot office - place pkg - parcel)
  (:init (van-at depot) (waiting pkg depot) (road depot office) (road office depot)
         (= (drive-time depot office) 6) (= (drive-time office depot) 6)
         (at 5 (office-open office))
         (at 8 (not (office-open office))))
  (:goal (delivered pkg)))
