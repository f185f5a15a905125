
(define (domain c) (:requirements :typing :durative-actions)
  (:types t)
  (:predicates (at ?x - t) (went ?x ?y - t))
  (:functions (cost ?x ?y - t) (rate))
  (:durative-action go :parameters (?x ?y - t) :duration (= ?duration (/ (cost ?x ?y) (rate)))
    :condition (at start (at ?x)) :effect (at end (went ?x ?y))))

;;;; problem
(define (problem p) (:domain c) (:objects a b c - t) (:init (at a) (= (rate) 2) (= (cost a b) -4) (= (cost a c) 3)) (:goal (went a c)))
