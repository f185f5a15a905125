; Equality: swapping the contents of two distinct slots, (not (= ?a ?b)).
(define (domain equality)
  (:requirements :strips :typing :equality :durative-actions)
  (:types slot)
  (:predicates (holds-red ?s - slot) (holds-blue ?s - slot))
  (:durative-action swap
    :parameters (?a ?b - slot)
    :duration (= ?duration 2)
    :condition (and (at start (holds-red ?a)) (at start (holds-blue ?b))
                    (at start (not (= ?a ?b))))
    :effect (and (at start (not (holds-red ?a))) (at start (not (holds-blue ?b)))
                 (at end (holds-red ?b)) (at end (holds-blue ?a)))))
