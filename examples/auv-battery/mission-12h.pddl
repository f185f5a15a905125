; The paper's 12-hour mission with a battery: sample Vent2, be back at the Surface by 20:00.
; Vent1 lies between the Surface and Vent2; Vent3 is 40 minutes beyond Vent1.
; Energy: surface<->vent1 300 Wh each way (240 propulsion + 60 hotel), vent1<->vent2 325,
; vent1<->vent3 200, a sample 44. The plan for Vent2 uses 1294 Wh of 1600 and leaves 306,
; above the 200 Wh reserve: room for one more sample on the way (44 Wh), not for Vent3
; (2 x 200 + 44 = 444 Wh more).
(define (problem auv-battery-12h)
  (:domain auv-battery)
  (:objects auv1 - auv surface - location vent1 vent2 vent3 - vent)
  (:init (at auv1 surface) (mission-open)
         (at 720 (not (mission-open)))
         (connected surface vent1) (connected vent1 surface)
         (connected vent1 vent2) (connected vent2 vent1)
         (connected vent1 vent3) (connected vent3 vent1)
         (= (transit surface vent1) 60) (= (transit vent1 surface) 60)
         (= (transit vent1 vent2) 65) (= (transit vent2 vent1) 65)
         (= (transit vent1 vent3) 40) (= (transit vent3 vent1) 40)
         (= (sample-time vent1) 11) (= (sample-time vent2) 11) (= (sample-time vent3) 11)
         (= (battery auv1) 1600)
         (= (propulsion auv1) 4) (= (hotel auv1) 1) (= (sampling-power auv1) 3))
  (:goal (and (sampled vent2) (at auv1 surface))))
