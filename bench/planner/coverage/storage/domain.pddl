; storage: hoists lift crates out of a container and drop them into the store areas of depots.
; A store area holds one hoist or one crate; the load area (a transit area) any number of hoists.
(define (domain storage)
  (:requirements :strips :typing :durative-actions)
  (:types hoist crate place area - object
          container depot - place
          storearea transitarea - area)
  (:predicates (clear ?s - storearea) (area-in ?s - storearea ?p - place)
               (crate-in ?c - crate ?p - place) (on ?c - crate ?s - storearea)
               (available ?h - hoist) (lifting ?h - hoist ?c - crate)
               (at ?h - hoist ?a - area) (connected ?a ?b - area))
  (:durative-action lift
    :parameters (?h - hoist ?c - crate ?s - storearea ?a - area ?p - place)
    :duration (= ?duration 2)
    :condition (and (at start (available ?h)) (at start (on ?c ?s)) (over all (at ?h ?a))
                    (over all (connected ?s ?a)) (over all (area-in ?s ?p)))
    :effect (and (at start (not (available ?h))) (at start (not (on ?c ?s)))
                 (at start (not (crate-in ?c ?p)))
                 (at end (lifting ?h ?c)) (at end (clear ?s))))
  (:durative-action drop
    :parameters (?h - hoist ?c - crate ?s - storearea ?a - area ?p - place)
    :duration (= ?duration 2)
    :condition (and (at start (lifting ?h ?c)) (at start (clear ?s)) (over all (at ?h ?a))
                    (over all (connected ?s ?a)) (over all (area-in ?s ?p)))
    :effect (and (at start (not (lifting ?h ?c))) (at start (not (clear ?s)))
                 (at end (available ?h)) (at end (on ?c ?s)) (at end (crate-in ?c ?p))))
  (:durative-action move
    :parameters (?h - hoist ?from ?to - storearea)
    :duration (= ?duration 1)
    :condition (and (at start (at ?h ?from)) (at start (clear ?to))
                    (over all (connected ?from ?to)))
    :effect (and (at start (not (at ?h ?from))) (at start (not (clear ?to)))
                 (at end (at ?h ?to)) (at end (clear ?from))))
  (:durative-action go-out
    :parameters (?h - hoist ?from - storearea ?to - transitarea)
    :duration (= ?duration 1)
    :condition (and (at start (at ?h ?from)) (over all (connected ?from ?to)))
    :effect (and (at start (not (at ?h ?from))) (at end (at ?h ?to)) (at end (clear ?from))))
  (:durative-action go-in
    :parameters (?h - hoist ?from - transitarea ?to - storearea)
    :duration (= ?duration 1)
    :condition (and (at start (at ?h ?from)) (at start (clear ?to))
                    (over all (connected ?from ?to)))
    :effect (and (at start (not (at ?h ?from))) (at start (not (clear ?to)))
                 (at end (at ?h ?to)))))
