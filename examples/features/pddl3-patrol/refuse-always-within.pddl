; refused: always-within needs a clock from a moment the plan chooses
(define (problem refuse-always-within) (:domain patrol)
  (:objects base hub x y z - place)
  (:init (at base) (daylight) (road base hub) (= (len base hub) 1))
  (:goal (and (at hub)))
  (:constraints (always-within 3 (at hub) (photo hub))))
