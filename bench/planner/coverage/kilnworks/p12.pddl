; 12 pieces (every third one large), 3 small kilns, 3 large, 1 of both types.
(define (problem kilnworks-12)
  (:domain kilnworks)
  (:objects p0 p1 p2 p3 p4 p5 p6 p7 p8 p9 p10 p11 - piece
            k0 - kiln8
            k1 - kiln8
            k2 - kiln8
            k3 - kiln20
            k4 - kiln20
            k5 - kiln20
            k6 - kiln8 k6 - kiln20)
  (:init (bench-free)
    (cold8 k0) (slot8 k0)
    (cold8 k1) (slot8 k1)
    (cold8 k2) (slot8 k2)
    (cold20 k3) (slot20 k3)
    (cold20 k4) (slot20 k4)
    (cold20 k5) (slot20 k5)
    (cold8 k6) (slot8 k6) (cold20 k6) (slot20 k6)
    (raw p0) (small p0)
    (raw p1) (small p1)
    (raw p2) (large p2)
    (raw p3) (small p3)
    (raw p4) (small p4)
    (raw p5) (large p5)
    (raw p6) (small p6)
    (raw p7) (small p7)
    (raw p8) (large p8)
    (raw p9) (small p9)
    (raw p10) (small p10)
    (raw p11) (large p11)
    (partner p0 p1)
    (partner p2 p3)
    (partner p4 p5)
    (partner p6 p7)
    (partner p8 p9)
    (partner p10 p11))
  (:goal (and (assembled p0) (assembled p1) (assembled p2) (assembled p3) (assembled p4) (assembled p5) (assembled p6) (assembled p7) (assembled p8) (assembled p9) (assembled p10) (assembled p11)))
  (:metric minimize (total-time)))
