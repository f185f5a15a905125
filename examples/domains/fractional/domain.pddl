; Non-integer durations, as literals and through static functions: a plan is valid only if
; its times are printed exactly (no rounding to 3 decimals of sums of these).
(define (domain fractional)
  (:requirements :strips :typing :durative-actions)
  (:types tank)
  (:predicates (empty ?t - tank) (full ?t - tank) (pump-free) (sealed ?t - tank))
  (:functions (fill-time ?t - tank))
  (:durative-action fill
    :parameters (?t - tank)
    :duration (= ?duration (fill-time ?t))
    :condition (and (at start (empty ?t)) (at start (pump-free)))
    :effect (and (at start (not (pump-free))) (at start (not (empty ?t)))
                 (at end (pump-free)) (at end (full ?t))))
  (:durative-action seal
    :parameters (?t - tank)
    :duration (= ?duration 0.25)
    :condition (at start (full ?t))
    :effect (at end (sealed ?t))))
