; Domain constants: the charger is named in the domain and used directly in an action.
(define (domain constants)
  (:requirements :strips :typing :durative-actions)
  (:types robot room)
  (:constants dock - room)
  (:predicates (in ?r - robot ?x - room) (door ?a ?b - room) (charged ?r - robot))
  (:durative-action move
    :parameters (?r - robot ?a ?b - room)
    :duration (= ?duration 5)
    :condition (and (at start (in ?r ?a)) (at start (door ?a ?b)))
    :effect (and (at start (not (in ?r ?a))) (at end (in ?r ?b))))
  (:durative-action charge
    :parameters (?r - robot)
    :duration (= ?duration 10)
    :condition (over all (in ?r dock))
    :effect (at end (charged ?r))))
