; (either ...) types: a refuel action whose vehicle parameter is a truck or a plane.
(define (domain either)
  (:requirements :strips :typing :durative-actions)
  (:types truck plane boat station)
  (:predicates (at ?v - (either truck plane boat) ?s - station) (fueled ?v - (either truck plane))
               (pump ?s - station))
  (:durative-action refuel
    :parameters (?v - (either truck plane) ?s - station)
    :duration (= ?duration 3)
    :condition (and (at start (pump ?s)) (over all (at ?v ?s)))
    :effect (at end (fueled ?v))))
