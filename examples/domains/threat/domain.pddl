; Threats: painting a part deletes (dry ?p) at its start, and assembling needs the part dry
; over all of its duration; drying restores it. A plan that paints while assembling is
; invalid, so the planner has to order the actions (promotion or demotion).
(define (domain threat)
  (:requirements :strips :typing :durative-actions)
  (:types part)
  (:predicates (dry ?p - part) (painted ?p - part) (assembled ?p - part) (wet ?p - part))
  (:durative-action paint
    :parameters (?p - part)
    :duration (= ?duration 3)
    :condition (at start (dry ?p))
    :effect (and (at start (not (dry ?p))) (at end (wet ?p)) (at end (painted ?p))))
  (:durative-action dry-off
    :parameters (?p - part)
    :duration (= ?duration 4)
    :condition (at start (wet ?p))
    :effect (and (at end (not (wet ?p))) (at end (dry ?p))))
  (:durative-action assemble
    :parameters (?p - part)
    :duration (= ?duration 2)
    :condition (and (at start (dry ?p)) (over all (dry ?p)))
    :effect (at end (assembled ?p))))
