; Three orders over four products with two stacks: one order must ship before the third starts.
(define (problem adl-order-stacks-1)
  (:domain adl-order-stacks)
  (:objects o1 o2 o3 - order p1 p2 p3 p4 - product k1 k2 - stack)
  (:init (free k1) (free k2) (machine-idle)
         (includes o1 p1) (includes o1 p2) (includes o2 p2) (includes o2 p3) (includes o3 p4)
         (= (make-time p1) 2) (= (make-time p2) 3) (= (make-time p3) 1) (= (make-time p4) 2))
  (:goal (and (shipped o1) (shipped o2) (shipped o3)))
  (:metric minimize (total-time)))
