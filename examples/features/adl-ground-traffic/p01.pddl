; Plane a taxis s1 -> s2 -> s3 -> gate g1; plane b s5 -> s4 -> gate g2. From s3 the blast of a
; reaches s4, so b must wait until a has left s3.
(define (problem adl-ground-traffic-1)
  (:domain adl-ground-traffic)
  (:objects a b - plane s1 s2 s3 s4 s5 g1 g2 - segment)
  (:init (at a s1) (occupied s1) (at b s5) (occupied s5)
         (link s1 s2) (link s2 s3) (link s3 g1) (link s5 s4) (link s4 g2)
         (blast s3 s4) (blast s3 s2) (blast s4 s5)
         (gate g1) (gate g2)
         (= (length s1) 3) (= (length s2) 4) (= (length s3) 2) (= (length s4) 3) (= (length s5) 3)
         (= (length g1) 1) (= (length g2) 1))
  (:goal (and (parked a) (parked b) (at a g1) (at b g2)))
  (:metric minimize (total-time)))
