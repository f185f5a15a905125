; preferences: daylight until 12 leaves time for x and one of y, z; z weighs more
(define (problem prefs-z) (:domain patrol)
  (:objects base hub x y z - place)
  (:init (at base) (daylight)
    (road base hub) (road hub base) (road hub x) (road x hub) (road hub y) (road y hub) (road x y) (road y x) (road base z) (road z base)
    (= (len base hub) 1) (= (len hub base) 1) (= (len hub x) 2) (= (len x hub) 2) (= (len hub y) 2) (= (len y hub) 2)
    (= (len x y) 6) (= (len y x) 6) (= (len base z) 3) (= (len z base) 3) (at 12 (not (daylight))))
  (:goal (and (photo x) (preference py (photo y)) (preference pz (photo z))))
  
  (:metric minimize (+ (* 5 (is-violated py)) (* 10 (is-violated pz)))))
