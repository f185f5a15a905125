
(define (domain locks) (:requirements :typing :durative-actions :negative-preconditions)
  (:types door)
  (:predicates (key ?d - door) (open ?d - door) (next ?d ?e - door) (blocked ?d - door) (spare))
  (:durative-action unlock :parameters (?d ?e - door) :duration (= ?duration 1)
    :condition (and (at start (key ?d)) (over all (next ?d ?e)) (at start (not (blocked ?e)))
                    (at start (not (spare))))
    :effect (and (at end (open ?e)) (at end (key ?e)) (at end (not (spare))))))

;;;; problem
(define (problem l) (:domain locks) (:objects d0 d1 d2 - door)
  (:init (key d0) (next d0 d1) (next d1 d2) (blocked d2)) (:goal (open d1)))
