; skywatch-compiled: skywatch with its time windows compiled into actions, as in the IPC's
; "compiled" variants: a clock of tick actions (fixed durations, one per phase) runs inside a
; day envelope whose length leaves one time unit of slack, so each phase, and the targets
; visible in it, happens at an almost fixed time. An image needs its phase to hold throughout.
(define (domain skywatch-compiled)
  (:requirements :strips :typing :durative-actions :equality)
  (:types satellite direction phase)
  (:predicates (pointing ?s - satellite ?d - direction) (ready ?s - satellite)
               (imaged ?d - direction) (now ?p - phase) (follows ?p ?q - phase)
               (visible-in ?d - direction ?p - phase) (clock-on) (dawn))
  (:functions (slew-time ?a ?b - direction) (phase-length ?p - phase) (day-length))
  (:durative-action day
    :parameters ()
    :duration (= ?duration (day-length))
    :condition (at start (dawn))
    :effect (and (at start (not (dawn))) (at start (clock-on)) (at end (not (clock-on)))))
  (:durative-action tick
    :parameters (?p ?q - phase)
    :duration (= ?duration (phase-length ?p))
    :condition (and (at start (now ?p)) (at start (follows ?p ?q)) (over all (clock-on)))
    :effect (and (at start (not (now ?p))) (at end (now ?q))))
  (:durative-action turn
    :parameters (?s - satellite ?from ?to - direction)
    :duration (= ?duration (slew-time ?from ?to))
    :condition (and (at start (pointing ?s ?from)) (at start (ready ?s))
                    (at start (not (= ?from ?to))))
    :effect (and (at start (not (pointing ?s ?from))) (at start (not (ready ?s)))
                 (at end (pointing ?s ?to)) (at end (ready ?s))))
  (:durative-action take-image
    :parameters (?s - satellite ?d - direction ?p - phase)
    :duration (= ?duration 2)
    :condition (and (over all (pointing ?s ?d)) (at start (ready ?s))
                    (at start (visible-in ?d ?p)) (over all (now ?p)))
    :effect (and (at start (not (ready ?s))) (at end (ready ?s)) (at end (imaged ?d)))))
