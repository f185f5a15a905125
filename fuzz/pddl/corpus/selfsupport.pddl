
(define (domain self) (:requirements :typing :durative-actions)
  (:types s)
  (:predicates (ready ?x - s) (powered ?x - s) (done ?x - s) (log ?x - s))
  (:durative-action work :parameters (?x - s) :duration (= ?duration 2)
    :condition (and (at start (ready ?x)) (over all (powered ?x)) (at end (log ?x)))
    :effect (and (at start (powered ?x)) (at end (not (powered ?x))) (at end (done ?x))))
  (:durative-action note :parameters (?x - s) :duration (= ?duration 1)
    :condition (over all (powered ?x))
    :effect (at end (log ?x))))

;;;; problem
(define (problem p) (:domain self) (:objects a b - s) (:init (ready a) (at 5 (ready b))) (:goal (done a)))
