; depots: trucks carry crates between depots and distributors; hoists stack and unstack them.
(define (domain depots)
  (:requirements :strips :typing :durative-actions)
  (:types place locatable - object
          depot distributor - place
          truck hoist surface - locatable
          pallet crate - surface)
  (:predicates (at ?x - locatable ?p - place) (on ?c - crate ?s - surface)
               (in ?c - crate ?t - truck) (lifting ?h - hoist ?c - crate)
               (available ?h - hoist) (clear ?s - surface))
  (:functions (drive-time ?a ?b - place))
  (:durative-action drive
    :parameters (?t - truck ?from ?to - place)
    :duration (= ?duration (drive-time ?from ?to))
    :condition (at start (at ?t ?from))
    :effect (and (at start (not (at ?t ?from))) (at end (at ?t ?to))))
  (:durative-action lift
    :parameters (?h - hoist ?c - crate ?s - surface ?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?h ?p)) (at start (available ?h)) (at start (at ?c ?p))
                    (at start (on ?c ?s)) (at start (clear ?c)))
    :effect (and (at start (not (at ?c ?p))) (at start (not (clear ?c)))
                 (at start (not (available ?h))) (at start (not (on ?c ?s)))
                 (at end (lifting ?h ?c)) (at end (clear ?s))))
  (:durative-action drop
    :parameters (?h - hoist ?c - crate ?s - surface ?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?h ?p)) (over all (at ?s ?p)) (at start (clear ?s))
                    (at start (lifting ?h ?c)))
    :effect (and (at start (not (clear ?s))) (at start (not (lifting ?h ?c)))
                 (at end (available ?h)) (at end (at ?c ?p)) (at end (clear ?c))
                 (at end (on ?c ?s))))
  (:durative-action load
    :parameters (?h - hoist ?c - crate ?t - truck ?p - place)
    :duration (= ?duration 3)
    :condition (and (over all (at ?h ?p)) (over all (at ?t ?p)) (at start (lifting ?h ?c)))
    :effect (and (at start (not (lifting ?h ?c))) (at end (in ?c ?t)) (at end (available ?h))))
  (:durative-action unload
    :parameters (?h - hoist ?c - crate ?t - truck ?p - place)
    :duration (= ?duration 4)
    :condition (and (over all (at ?h ?p)) (over all (at ?t ?p)) (at start (in ?c ?t))
                    (at start (available ?h)))
    :effect (and (at start (not (in ?c ?t))) (at start (not (available ?h)))
                 (at end (lifting ?h ?c)))))
