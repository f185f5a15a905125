
(define (domain transit)
  (:requirements :typing :durative-actions :negative-preconditions :equality)
  (:types auv location - object vent - location)
  (:constants surface - location)
  (:predicates (at ?a - auv ?l - location) (connected ?x ?y - location) (sampled ?v - vent))
  (:functions (transit ?x ?y - location) - number)
  (:durative-action go
    :parameters (?a - auv ?from ?to - location)
    :duration (= ?duration (transit ?from ?to))
    :condition (and (at start (at ?a ?from)) (over all (connected ?from ?to))
                    (at start (not (= ?from ?to))))
    :effect (and (at start (not (at ?a ?from))) (at end (at ?a ?to))))
  (:durative-action sample
    :parameters (?a - auv ?v - vent)
    :duration (= ?duration 2.5)
    :condition (over all (at ?a ?v))
    :effect (at end (sampled ?v))))

;;;; problem

(define (problem transit-1)
  (:domain transit)
  (:objects auv1 - auv wp island - location vent1 vent2 vent3 - vent)
  (:init (at auv1 surface)
         (connected surface wp) (connected wp surface) (connected wp vent1) (connected vent1 wp)
         (connected vent1 vent2) (connected vent2 vent1) (connected island island)
         (= (transit surface wp) 1.5) (= (transit wp surface) 1.5) (= (transit wp vent1) 2)
         (= (transit vent1 wp) 2) (= (transit vent1 vent2) 0.25)
         (= (transit island island) 1))
  (:goal (and (sampled vent2) (at auv1 surface)))
  (:metric minimize (total-time)))
