; The paper's 12-hour mission (Fig. 1): sample Vent2, be back at the Surface by 20:00.
; Minutes from 8:00. Vent1 lies between the Surface and Vent2.
(define (problem mission-12h)
  (:domain auv)
  (:objects auv1 - auv
            surface - location
            vent1 vent2 - vent)
  (:init
    (at auv1 surface)
    (mission-open)
    (at 720 (not (mission-open)))     ; 20:00
    (connected surface vent1) (connected vent1 surface)
    (connected vent1 vent2) (connected vent2 vent1)
    (= (transit surface vent1) 60) (= (transit vent1 surface) 60)
    (= (transit vent1 vent2) 65) (= (transit vent2 vent1) 65)
    (= (sample-time vent1) 11) (= (sample-time vent2) 11)
    (= (rendezvous-time) 10)
    (= (recover-time) 1))
  (:goal (and (sampled vent2)
              (at auv1 surface)))
  (:metric minimize (total-time)))
