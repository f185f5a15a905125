; Fill times in sevenths, elevenths, ..., thirty-firsts: an exact resolution would need
; 1000 * 7 * 11 * 13 * 17 * 19 * 23 * 29 * 31 ticks per time unit, beyond the time type's safe
; range. The front end rounds them to 1e6 ticks per time unit (an error below 5e-7 time units,
; far inside the 0.001 tolerance of plan validators) and says so in a note.
(define (problem rational-durations-p02)
  (:domain rational-durations)
  (:objects t7 t11 t13 t17 t19 t23 t29 t31 - tank)
  (:init (empty t7) (empty t11) (empty t13) (empty t17) (empty t19) (empty t23) (empty t29)
         (empty t31) (pump-free)
         (= (volume t7) 10) (= (flow t7) 7)
         (= (volume t11) 10) (= (flow t11) 11)
         (= (volume t13) 10) (= (flow t13) 13)
         (= (volume t17) 10) (= (flow t17) 17)
         (= (volume t19) 10) (= (flow t19) 19)
         (= (volume t23) 10) (= (flow t23) 23)
         (= (volume t29) 10) (= (flow t29) 29)
         (= (volume t31) 10) (= (flow t31) 31))
  (:goal (and (checked t7) (checked t11) (checked t13) (checked t17) (checked t19) (checked t23)
              (checked t29) (checked t31))))
