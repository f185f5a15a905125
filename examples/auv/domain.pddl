; Sextant AUV domain: the vehicle of "Goal addition in continuous plan execution".
; Time unit: minutes from the start of the mission (8:00 = 0, 20:00 = 720) for the 12-hour
; missions; 1 Hz ticks for the experiment model. Transit times are static functions.
; See README.md for the model and the numbers it reproduces.
(define (domain auv)
  (:requirements :strips :typing :durative-actions :timed-initial-literals)
  (:types auv location - object
          vent - location)            ; a vent is a location with something to sample
  (:predicates
    (at ?v - auv ?l - location)
    (connected ?from ?to - location)  ; static: a transit exists
    (recovery-point ?l - location)    ; static: where the vehicle can be recovered
    (mission-open)                    ; true until the end of the mission (a TIL deletes it)
    (rendezvous-window ?l - location) ; opened and closed by TILs
    (recovery-open)                   ; opened by a TIL at the end of the horizon
    (sampled ?x - vent)
    (met-ship ?v - auv)
    (recovered ?v - auv))
  (:functions
    (transit ?from ?to - location)    ; minutes (or ticks)
    (sample-time ?x - vent)
    (rendezvous-time)
    (recover-time))

  ; Transit through the water column. The vehicle is nowhere while it moves.
  (:durative-action go
    :parameters (?v - auv ?from ?to - location)
    :duration (= ?duration (transit ?from ?to))
    :condition (and (at start (at ?v ?from))
                    (at start (connected ?from ?to))
                    (at start (mission-open))
                    (over all (mission-open)))
    :effect (and (at start (not (at ?v ?from)))
                 (at end (at ?v ?to))))

  ; Survey and sample a vent; the vehicle stays on site while it does.
  (:durative-action sample
    :parameters (?v - auv ?x - vent)
    :duration (= ?duration (sample-time ?x))
    :condition (and (at start (at ?v ?x))
                    (over all (at ?v ?x))
                    (at start (mission-open))
                    (over all (mission-open)))
    :effect (at end (sampled ?x)))

  ; Meet the support ship at a location while its window is open (the "at the surface
  ; around 13:00" requirement of the paper's experiment).
  (:durative-action rendezvous
    :parameters (?v - auv ?l - location)
    :duration (= ?duration (rendezvous-time))
    :condition (and (at start (at ?v ?l))
                    (at start (rendezvous-window ?l))
                    (over all (at ?v ?l)))
    :effect (at end (met-ship ?v)))

  ; Be recovered at a recovery point once recovery opens (the end of the horizon): the
  ; experiment model's "At Ship, ending at or after tick 200".
  (:durative-action recover
    :parameters (?v - auv ?l - location)
    :duration (= ?duration (recover-time))
    :condition (and (at start (at ?v ?l))
                    (at start (recovery-point ?l))
                    (at start (recovery-open))
                    (over all (at ?v ?l))
                    (at end (at ?v ?l)))
    :effect (at end (recovered ?v)))
)
