; The paper's experiment mission: sample Vent2, be at the Surface around 13:00 (meet the
; ship in a window 12:50-13:10), and be back at the Surface by 20:00. Minutes from 8:00.
(define (problem mission-12h-surface1300)
  (:domain auv)
  (:objects auv1 - auv
            surface - location
            vent1 vent2 - vent)
  (:init
    (at auv1 surface)
    (mission-open)
    (at 290 (rendezvous-window surface))        ; 12:50
    (at 310 (not (rendezvous-window surface)))  ; 13:10
    (at 720 (not (mission-open)))               ; 20:00
    (connected surface vent1) (connected vent1 surface)
    (connected vent1 vent2) (connected vent2 vent1)
    (= (transit surface vent1) 60) (= (transit vent1 surface) 60)
    (= (transit vent1 vent2) 65) (= (transit vent2 vent1) 65)
    (= (sample-time vent1) 11) (= (sample-time vent2) 11)
    (= (rendezvous-time) 10)
    (= (recover-time) 1))
  (:goal (and (sampled vent2)
              (met-ship auv1)
              (at auv1 surface)))
  (:metric minimize (total-time)))
