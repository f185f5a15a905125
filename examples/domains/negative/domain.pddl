; Negative preconditions: a machine can start a job only when it is not busy and the job is
; not already done; a negative goal asks that the alarm be off at the end.
(define (domain negative)
  (:requirements :strips :typing :negative-preconditions :durative-actions)
  (:types machine job)
  (:predicates (busy ?m - machine) (done ?j - job) (alarm))
  (:durative-action run
    :parameters (?m - machine ?j - job)
    :duration (= ?duration 4)
    :condition (and (at start (not (busy ?m))) (at start (not (done ?j))))
    :effect (and (at start (busy ?m)) (at end (not (busy ?m))) (at end (done ?j))
                 (at end (alarm))))
  (:durative-action reset
    :parameters (?m - machine)
    :duration (= ?duration 1)
    :condition (and (at start (alarm)) (over all (not (busy ?m))))
    :effect (at end (not (alarm)))))
