; Two refuels (truck and plane) at one pump; the boat is not a refuel candidate.
(define (problem either-p01)
  (:domain either)
  (:objects t1 - truck p1 - plane b1 - boat s1 - station)
  (:init (pump s1) (at t1 s1) (at p1 s1) (at b1 s1))
  (:goal (and (fueled t1) (fueled p1))))
