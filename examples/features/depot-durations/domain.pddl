; A depots-like temporal domain with derived durations, as in the IPC's depots-time and
; satellite-time: a drive takes distance / speed, a hoist takes weight / power. With integer
; distances, speeds, weights and powers the durations are fractions (86/9, 41/7, 20/3, ...),
; which `sextant solve` plans exactly with no flag.
(define (domain depot-durations)
  (:requirements :strips :typing :durative-actions)
  (:types place locatable - object truck hoist crate - locatable)
  (:predicates (at ?x - locatable ?p - place) (in ?c - crate ?t - truck)
               (available ?h - hoist) (road ?from ?to - place))
  (:functions (distance ?from ?to - place) (speed ?t - truck) (weight ?c - crate)
              (power ?h - hoist))
  (:durative-action drive
    :parameters (?t - truck ?from ?to - place)
    :duration (= ?duration (/ (distance ?from ?to) (speed ?t)))
    :condition (and (at start (at ?t ?from)) (over all (road ?from ?to)))
    :effect (and (at start (not (at ?t ?from))) (at end (at ?t ?to))))
  (:durative-action load
    :parameters (?h - hoist ?c - crate ?t - truck ?p - place)
    :duration (= ?duration (/ (weight ?c) (power ?h)))
    :condition (and (over all (at ?h ?p)) (at start (available ?h)) (at start (at ?c ?p))
                    (over all (at ?t ?p)))
    :effect (and (at start (not (available ?h))) (at start (not (at ?c ?p)))
                 (at end (in ?c ?t)) (at end (available ?h))))
  (:durative-action unload
    :parameters (?h - hoist ?c - crate ?t - truck ?p - place)
    :duration (= ?duration (/ (weight ?c) (power ?h)))
    :condition (and (over all (at ?h ?p)) (at start (available ?h)) (at start (in ?c ?t))
                    (over all (at ?t ?p)))
    :effect (and (at start (not (available ?h))) (at start (not (in ?c ?t)))
                 (at end (at ?c ?p)) (at end (available ?h)))))
