; The AUV of examples/auv with a battery (issue 24): the paper's 12-hour mission, where every
; transit and every sample costs energy. Time unit: minutes from 08:00; energy: Wh.
; A transit draws its propulsion energy at its start (the vehicle must be able to pay for it)
; and the hotel load (computers, sensors) over its duration, charged at its end; a sample
; draws its sensors' power and the hotel load, charged at its end. The mission configuration
; (mission-12h.textproto) names (battery auv1) as a resource and keeps a reserve for the way
; home.
(define (domain auv-battery)
  (:requirements :typing :durative-actions :timed-initial-literals :numeric-fluents)
  (:types auv location - object
          vent - location)
  (:predicates (at ?v - auv ?l - location)
               (connected ?from ?to - location)
               (mission-open)
               (sampled ?x - vent))
  (:functions (transit ?from ?to - location)
              (sample-time ?x - vent)
              (battery ?v - auv)
              (propulsion ?v - auv)
              (hotel ?v - auv)
              (sampling-power ?v - auv))
  (:durative-action go
    :parameters (?v - auv ?from ?to - location)
    :duration (= ?duration (transit ?from ?to))
    :condition (and (at start (at ?v ?from))
                    (at start (connected ?from ?to))
                    (at start (mission-open))
                    (over all (mission-open)))
    :effect (and (at start (not (at ?v ?from)))
                 (at start (decrease (battery ?v) (* (propulsion ?v) (transit ?from ?to))))
                 (at end (decrease (battery ?v) (* ?duration (hotel ?v))))
                 (at end (at ?v ?to))))
  (:durative-action sample
    :parameters (?v - auv ?x - vent)
    :duration (= ?duration (sample-time ?x))
    :condition (and (at start (at ?v ?x))
                    (over all (at ?v ?x))
                    (at start (mission-open))
                    (over all (mission-open)))
    :effect (and (at end (decrease (battery ?v) (* ?duration (+ (sampling-power ?v) (hotel ?v)))))
                 (at end (sampled ?x)))))
