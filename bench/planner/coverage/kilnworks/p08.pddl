; 8 pieces (every third one large), 2 small kilns, 2 large, 1 of both types.
(define (problem kilnworks-8)
  (:domain kilnworks)
  (:objects p0 p1 p2 p3 p4 p5 p6 p7 - piece
            k0 - kiln8
            k1 - kiln8
            k2 - kiln20
            k3 - kiln20
            k4 - kiln8 k4 - kiln20)
  (:init (bench-free)
    (cold8 k0) (slot8 k0)
    (cold8 k1) (slot8 k1)
    (cold20 k2) (slot20 k2)
    (cold20 k3) (slot20 k3)
    (cold8 k4) (slot8 k4) (cold20 k4) (slot20 k4)
    (raw p0) (small p0)
    (raw p1) (small p1)
    (raw p2) (large p2)
    (raw p3) (small p3)
    (raw p4) (small p4)
    (raw p5) (large p5)
    (raw p6) (small p6)
    (raw p7) (small p7)
    (partner p0 p1)
    (partner p2 p3)
    (partner p4 p5)
    (partner p6 p7))
  (:goal (and (assembled p0) (assembled p1) (assembled p2) (assembled p3) (assembled p4) (assembled p5) (assembled p6) (assembled p7)))
  (:metric minimize (total-time)))
