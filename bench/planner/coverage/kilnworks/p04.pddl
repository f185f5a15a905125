; 4 pieces (every third one large), 1 small kilns, 1 large, 1 of both types.
(define (problem kilnworks-4)
  (:domain kilnworks)
  (:objects p0 p1 p2 p3 - piece
            k0 - kiln8
            k1 - kiln20
            k2 - kiln8 k2 - kiln20)
  (:init (bench-free)
    (cold8 k0) (slot8 k0)
    (cold20 k1) (slot20 k1)
    (cold8 k2) (slot8 k2) (cold20 k2) (slot20 k2)
    (raw p0) (small p0)
    (raw p1) (small p1)
    (raw p2) (large p2)
    (raw p3) (small p3)
    (partner p0 p1)
    (partner p2 p3))
  (:goal (and (assembled p0) (assembled p1) (assembled p2) (assembled p3)))
  (:metric minimize (total-time)))
