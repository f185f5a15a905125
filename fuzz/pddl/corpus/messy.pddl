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

;;;; problem
(define (problem MESSY-1) (:domain MESSY-ROVERS)
  ; Base1 and Cam0 are domain constants repeated here, as real problem files do.
  (:objects R1 - Rover WP1 WP2 - Waypoint Base1 - Base Cam0 - Camera)
  (:init (At r1 base1)
         (Visible Base1 WP1) (Visible WP1 Base1) (Visible WP1 WP2) (Visible WP2 WP1)
         (= (distance base1 wp1) 10) (= (distance wp1 base1) 10)
         (= (distance wp1 wp2) 2.5) (= (distance wp2 wp1) 2.5)
         (= (speed r1) 4) (= (setup-time) 1.25)
         (daylight)
         (at 12.5 (not (daylight))) (AT 20 (daylight)))
  (:goal (AND (has-image wp2) (At R1 Base1) (not (busy r1))))
  (:metric minimize (total-time)))
