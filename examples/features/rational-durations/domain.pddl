; Durations that are not finite decimals, or finer than the usual 0.001: 1/3, 20/7, 86/9 and
; 0.5297 (as literals and as quotients of static functions). `sextant solve` plans it with no
; flag: the front end picks the resolution from the durations (here 630000 ticks per time unit,
; the smallest multiple of 1000 at which every one of them is a whole number of ticks).
; One pump fills the tanks one after the other, so that the start times are sums of these.
(define (domain rational-durations)
  (:requirements :strips :typing :durative-actions :timed-initial-literals)
  (:types tank)
  (:predicates (empty ?t - tank) (full ?t - tank) (pump-free) (checked ?t - tank))
  (:functions (volume ?t - tank) (flow ?t - tank))
  (:durative-action fill
    :parameters (?t - tank)
    :duration (= ?duration (/ (volume ?t) (flow ?t)))
    :condition (and (at start (empty ?t)) (at start (pump-free)))
    :effect (and (at start (not (pump-free))) (at start (not (empty ?t)))
                 (at end (pump-free)) (at end (full ?t))))
  (:durative-action check
    :parameters (?t - tank)
    :duration (= ?duration (/ 1 3))
    :condition (and (at start (full ?t)) (over all (full ?t)))
    :effect (at end (checked ?t))))
