; skywatch: satellites image targets that are only visible inside time windows (timed initial
; literals). Many goals, each with its own deadline: the window's close.
(define (domain skywatch)
  (:requirements :strips :typing :durative-actions :timed-initial-literals :equality)
  (:types satellite direction)
  (:predicates (pointing ?s - satellite ?d - direction) (ready ?s - satellite)
               (visible ?d - direction) (imaged ?d - direction))
  (:functions (slew-time ?a ?b - direction))
  (:durative-action turn
    :parameters (?s - satellite ?from ?to - direction)
    :duration (= ?duration (slew-time ?from ?to))
    :condition (and (at start (pointing ?s ?from)) (at start (ready ?s))
                    (at start (not (= ?from ?to))))
    :effect (and (at start (not (pointing ?s ?from))) (at start (not (ready ?s)))
                 (at end (pointing ?s ?to)) (at end (ready ?s))))
  (:durative-action take-image
    :parameters (?s - satellite ?d - direction)
    :duration (= ?duration 2)
    :condition (and (over all (pointing ?s ?d)) (at start (ready ?s)) (over all (visible ?d)))
    :effect (and (at start (not (ready ?s))) (at end (ready ?s)) (at end (imaged ?d)))))
