; A rover on a road map takes photos (daylight needed over the whole shot). Written for
; Sextant's PDDL3 tests (planner/pddl3): each problem adds one constraint or preferences that
; change the plan.
(define (domain patrol)
  (:requirements :strips :typing :durative-actions :numeric-fluents :timed-initial-literals
                 :constraints :preferences)
  (:types place)
  (:predicates (at ?p - place) (road ?a ?b - place) (photo ?p - place) (daylight))
  (:functions (len ?a ?b - place))
  (:durative-action move
    :parameters (?a ?b - place)
    :duration (= ?duration (len ?a ?b))
    :condition (and (at start (at ?a)) (over all (road ?a ?b)))
    :effect (and (at start (not (at ?a))) (at end (at ?b))))
  (:durative-action shoot
    :parameters (?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?p)) (over all (daylight)))
    :effect (at end (photo ?p))))
