; 4 fuses, 4 matches, one hand.
(define (problem fusebox-4)
  (:domain fusebox)
  (:objects m0 m1 m2 m3 - match f0 f1 f2 f3 - fuse)
  (:init (handfree) (unused m0) (unused m1) (unused m2) (unused m3))
  (:goal (and (mended f0) (mended f1) (mended f2) (mended f3)))
  (:metric minimize (total-time)))
