; Duration inequalities: charging takes between a minimum and a maximum time, and the
; planner chooses; a drone flies only while its battery is charged.
(define (domain flexible)
  (:requirements :strips :typing :durative-actions :duration-inequalities)
  (:types drone)
  (:predicates (charged ?d - drone) (docked ?d - drone) (flown ?d - drone))
  (:functions (min-charge ?d - drone) (max-charge ?d - drone))
  (:durative-action charge
    :parameters (?d - drone)
    :duration (and (>= ?duration (min-charge ?d)) (<= ?duration (max-charge ?d)))
    :condition (over all (docked ?d))
    :effect (at end (charged ?d)))
  (:durative-action fly
    :parameters (?d - drone)
    :duration (and (>= ?duration 2) (<= ?duration (* 2 (min-charge ?d))))
    :condition (and (at start (charged ?d)) (at start (docked ?d)))
    :effect (and (at start (not (docked ?d))) (at end (docked ?d))
                 (at end (not (charged ?d))) (at end (flown ?d)))))
