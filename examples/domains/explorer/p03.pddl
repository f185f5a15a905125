; One rover, three soil samples but one store: report each sample before taking the next.
(define (problem explorer-p03)
  (:domain explorer)
  (:objects spirit - rover
            base a b c - waypoint
            cam1 - camera
            flag - target)
  (:init (rover-at spirit base) (store-free spirit) (channel-free)
         (path spirit base a) (path spirit a base)
         (path spirit base b) (path spirit b base)
         (path spirit base c) (path spirit c base)
         (= (drive-time spirit base a) 3) (= (drive-time spirit a base) 3)
         (= (drive-time spirit base b) 4.5) (= (drive-time spirit b base) 4.5)
         (= (drive-time spirit base c) 6) (= (drive-time spirit c base) 6)
         (= (sample-time spirit) 2) (= (transmit-time) 1.5)
         (soil-at a) (soil-at b) (soil-at c)
         (on-board cam1 spirit) (calibration-target cam1 flag) (visible-from flag base)
         (lander-in-view base))
  (:goal (and (soil-reported a) (soil-reported b) (soil-reported c)))
  (:metric minimize (total-time)))
