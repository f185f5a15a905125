(define (problem explorer-p01)
  (:domain explorer)
  (:objects spirit - rover
            base crater ridge - waypoint
            cam1 - camera
            flag dune - target)
  (:init (rover-at spirit base) (store-free spirit) (channel-free)
         (path spirit base crater) (path spirit crater base)
         (path spirit crater ridge) (path spirit ridge crater)
         (= (drive-time spirit base crater) 12.5) (= (drive-time spirit crater base) 12.5)
         (= (drive-time spirit crater ridge) 8) (= (drive-time spirit ridge crater) 8)
         (= (sample-time spirit) 10) (= (transmit-time) 4)
         (soil-at crater)
         (on-board cam1 spirit) (calibration-target cam1 flag)
         (visible-from flag base) (visible-from dune ridge)
         (lander-in-view base) (lander-in-view ridge))
  (:goal (and (soil-reported crater) (image-reported dune)))
  (:metric minimize (total-time)))
