; A messy domain in the style of real IPC files: upper case, comments everywhere, constants,
; an action named like a predicate, PDDL 3.1 "- number" functions, (either ...) types.
(define (DOMAIN Messy-Rovers)   ; a comment after the header
  (:REQUIREMENTS :typing :durative-actions :duration-inequalities :negative-preconditions
                 :equality :timed-initial-literals :fluents)
  (:types Rover Camera - object
          Waypoint Base - Place  ; Place is declared by being mentioned
  )
  (:constants Base1 - Base Cam0 - Camera)
  (:predicates (At ?r - Rover ?p - Place)
               (CALIBRATE ?c - Camera)   ; a predicate named like an action
               (calibrated ?c - Camera)
               (Visible ?x - Place ?y - Place)
               (has-image ?p - (either Waypoint Base))
               (daylight)
               (busy ?r - Rover))
  (:functions (distance ?x ?y - Place) - number
              (speed ?r - Rover) - NUMBER
              (setup-time) - number)
  (:durative-action NAVIGATE
    :parameters (?r - Rover ?from ?to - Place)
    :duration (= ?duration (/ (distance ?from ?to) (speed ?r)))
    :condition (and (at start (At ?r ?from)) (over all (Visible ?from ?to))
                    (at start (not (busy ?r)))
                    (at start (not (= ?from ?to))))
    :effect (and (at start (not (At ?r ?from))) (at end (At ?r ?to))))
  (:durative-action calibrate   ; same name as a predicate
    :parameters (?r - Rover ?c - Camera)
    :duration (and (>= ?duration (setup-time)) (<= ?duration (* 2 (setup-time))))
    :condition (and (at start (daylight)) (over all (daylight)))
    :effect (and (at start (busy ?r)) (at end (not (busy ?r)))
                 (at end (CALIBRATE ?c)) (at end (calibrated ?c))))
  (:durative-action Take-Image
    :parameters (?r - Rover ?c - Camera ?p - (either Waypoint Base))
    :duration (= ?duration 0.5)
    :condition (and (at start (calibrated ?c)) (over all (At ?r ?p)) (at end (daylight)))
    :effect (and (at end (has-image ?p)) (at end (not (calibrated ?c))))))
