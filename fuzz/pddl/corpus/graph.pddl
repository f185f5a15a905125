
(define (domain g) (:requirements :typing :durative-actions :equality :negative-preconditions)
  (:types truck loc)
  (:predicates (at ?t - truck ?l - loc) (road ?a ?b - loc))
  (:durative-action drive :parameters (?t - truck ?a ?b - loc) :duration (= ?duration 1)
    :condition (and (at start (at ?t ?a)) (at start (road ?a ?b)) (at start (not (= ?a ?b))))
    :effect (and (at start (not (at ?t ?a))) (at end (at ?t ?b)))))

;;;; problem
(define (problem g) (:domain g) (:objects t - truck l0 l1 l2 - loc) (:init (at t l0) (road l0 l1) (road l1 l2) (road l1 l1)) (:goal (at t l2)))
