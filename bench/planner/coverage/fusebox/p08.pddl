; 8 fuses, 8 matches, one hand.
(define (problem fusebox-8)
  (:domain fusebox)
  (:objects m0 m1 m2 m3 m4 m5 m6 m7 - match f0 f1 f2 f3 f4 f5 f6 f7 - fuse)
  (:init (handfree) (unused m0) (unused m1) (unused m2) (unused m3) (unused m4) (unused m5) (unused m6) (unused m7))
  (:goal (and (mended f0) (mended f1) (mended f2) (mended f3) (mended f4) (mended f5) (mended f6) (mended f7)))
  (:metric minimize (total-time)))
