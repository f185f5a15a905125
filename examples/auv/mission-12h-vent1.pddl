; The experiment mission after the new goal of 11:30: sample Vent1 as well. Offline, all
; goals are known at 8:00; the executive adds (sampled vent1) during execution instead.
(define (problem mission-12h-vent1)
  (:domain auv)
  (:objects auv1 - auv
            surface - location
            vent1 vent2 - vent)
  (:init
    (at auv1 surface)
    (mission-open)
    (at 290 (rendezvous-window surface))
    (at 310 (not (rendezvous-window surface)))
    (at 720 (not (mission-open)))
    (connected surface vent1) (connected vent1 surface)
    (connected vent1 vent2) (connected vent2 vent1)
    (= (transit surface vent1) 60) (= (transit vent1 surface) 60)
    (= (transit vent1 vent2) 65) (= (transit vent2 vent1) 65)
    (= (sample-time vent1) 11) (= (sample-time vent2) 11)
    (= (rendezvous-time) 10)
    (= (recover-time) 1))
  (:goal (and (sampled vent2)
              (sampled vent1)
              (met-ship auv1)
              (at auv1 surface)))
  (:metric minimize (total-time)))
