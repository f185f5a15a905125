; 2 fuses, 2 matches, one hand.
(define (problem fusebox-2)
  (:domain fusebox)
  (:objects m0 m1 - match f0 f1 - fuse)
  (:init (handfree) (unused m0) (unused m1))
  (:goal (and (mended f0) (mended f1)))
  (:metric minimize (total-time)))
